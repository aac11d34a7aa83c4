add_library(casmf_sph INTERFACE)  # placeholder until the room has sources
