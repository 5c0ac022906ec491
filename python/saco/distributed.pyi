"""Type stubs of saco.distributed (the runtime docstrings are in distributed.py)."""

import os
from typing import Any, Callable, Dict, List, Optional, Union

__all__: List[str]

def bench(
    request: Union[str, bytes, "os.PathLike[str]", Dict[str, Any], None],
    out_dir: Union[str, "os.PathLike[str]"],
    client: Optional[Any] = ...,
    *,
    chunk_size: Optional[int] = ...,
    pictures: bool = ...,
    resume: bool = ...,
    on_progress: Optional[Callable[[int, int], None]] = ...,
) -> Dict[str, Any]:
    """Runs a bench request over the workers of a ``dask.distributed`` Client."""
