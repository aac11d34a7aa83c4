"""casmf: the CASM-F constitutive model of freezing and thawing soils from Python.

Material files, single and batched constitutive steps with numpy, stress paths, calibration
and the SPH outputs; see docs/python.md. Errors are casmf.InputError (bad input: file, key,
what was expected), casmf.ParameterError and casmf.NumericalError, with the messages of the
casmf command line.
"""

from ._casmf import InputError, NumericalError, ParameterError, __version__, git_commit
from ._api import (DICT_FILE_NAME, PATH_COLUMNS, STATE_FIELDS, STATUS_NAMES, ZERO_CELSIUS,
                   Material, PathRun, Record, calibrate, integrate, integrate_batch,
                   load_material, run_path)
from .sph import SphOutputs, read_probes, read_profiles, read_summary, read_sph

__all__ = [
    "InputError", "NumericalError", "ParameterError", "__version__", "git_commit",
    "DICT_FILE_NAME", "PATH_COLUMNS", "STATE_FIELDS", "STATUS_NAMES", "ZERO_CELSIUS",
    "Material", "PathRun", "Record", "calibrate", "integrate", "integrate_batch",
    "load_material", "run_path",
    "SphOutputs", "read_probes", "read_profiles", "read_summary", "read_sph",
]
