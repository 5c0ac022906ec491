// The client of the /api endpoints of `saco serve` (docs/viewer.md): one fetch wrapper that
// answers the JSON document or throws an ApiError with the server's message.

export class ApiError extends Error {
    constructor(status, message) {
        super(message);
        this.status = status;
    }
}

export async function api(path, options) {
    let res;
    try {
        res = await fetch(path, options);
    } catch (e) {
        throw new ApiError(0, 'the server is not reachable (' + e.message + ')');
    }
    const text = await res.text();
    let doc = null;
    try {
        doc = JSON.parse(text);
    } catch (e) {
        doc = null;
    }
    if (!res.ok) {
        const msg =
            doc && typeof doc.error === 'string' ? doc.error : `${res.status} ${res.statusText}`;
        throw new ApiError(res.status, msg);
    }
    if (doc === null) throw new ApiError(res.status, 'the server answered without JSON');
    return doc;
}

export function mapPath(name) {
    return '/api/maps/' + name.split('/').map(encodeURIComponent).join('/');
}
