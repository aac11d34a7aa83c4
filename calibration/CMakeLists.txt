add_library(casmf_calibration INTERFACE)  # placeholder until the room has sources
