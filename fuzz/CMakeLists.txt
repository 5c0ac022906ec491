# fuzz targets (SACO_FUZZ=ON)
