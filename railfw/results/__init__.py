"""Results: NetCDF files with checksums, provenance attributes and the plots of each study.
"""
