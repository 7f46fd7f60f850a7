//! UaavPlant FMU (glue pending)
