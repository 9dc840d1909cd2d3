"""dodeca: design, analyse and fly modular multirotor vehicles built from dodecahedron-shaped
rotor modules.

A thin layer over the C++ library: every function calls the same entry point as the `dodeca`
command line, so it gives the CLI's numbers, and the `json` attribute of every result is the
object that `dodeca <verb> --json` prints. See docs/python_api.md.
"""

from ._dodeca import (  # noqa: F401  (the public surface)
    Allocation,
    CancelToken,
    Configuration,
    Error,
    Export,
    Infeasible,
    InputError,
    Model,
    Optimization,
    Simulation,
    SolverError,
    Structure,
    allocate,
    builtins,
    builtins_info,
    directory_export_formats,
    export,
    export_formats,
    model,
    optimize,
    rotor_directions,
    simulate,
    structure,
    tune_allocator_for_solvers,
    __version__,
)

__all__ = [
    "Allocation", "CancelToken", "Configuration", "Error", "Export", "Infeasible", "InputError", "Model",
    "Optimization", "Simulation", "SolverError", "Structure", "allocate", "builtins", "builtins_info",
    "directory_export_formats", "export", "export_formats", "model", "optimize", "rotor_directions", "simulate", "structure",
    "tune_allocator_for_solvers",
]
