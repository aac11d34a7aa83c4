add_library(casmf_driver INTERFACE)  # placeholder until the room has sources
