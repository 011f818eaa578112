"""pilsencube: optical attitude determination for the PilsenCUBE picosatellite.

Re-derives J. Karel's 2013 master thesis (University of West Bohemia) in Python: radiation
sources, detector models, the forward model ``simulate``, and the thesis's numbers in
``reproduce``.
"""
from importlib import metadata as _metadata

from .geometry import FACE_NORMALS, azel_to_vector, incidence_angles_deg, vector_to_azel
from .scene import Readings, Scene, simulate
from .reproduce import reproduce
from .attitude import Estimate, estimate

__all__ = [
    "FACE_NORMALS",
    "azel_to_vector",
    "vector_to_azel",
    "incidence_angles_deg",
    "Scene",
    "Readings",
    "simulate",
    "reproduce",
    "estimate",
    "Estimate",
]
try:  # the version is pyproject.toml's, read from the installed package's metadata
    __version__ = _metadata.version("pilsencube")
except _metadata.PackageNotFoundError:  # a source tree put on sys.path without installing it
    __version__ = "0+unknown"
