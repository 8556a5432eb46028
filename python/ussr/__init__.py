# SPDX-License-Identifier: MIT
"""ussr: the Unified Simulator for Self-Reconfigurable Robots.

The C++ core (ODE physics, ATRON model, descriptions) lives in the private
extension ``ussr._core``; this package re-exports the parts users need and adds
the Pythonic layer (``Simulation``, bundled robots, the command line).
"""

import os as _os

# a simulation runs on one core; numpy's OpenBLAS would otherwise start a thread per core that spins
# after each call (3% of a trial's CPU time in perf, taken from the cores other trials run on). Only
# takes effect if numpy was not imported first.
_os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from ._core import (  # noqa: E402
    ATRON_UNIT,
    MTRAN_CELL,
    CollisionShape,
    CommConfig,
    CommCounters,
    Connection,
    ConnectionDef,
    ConnectorState,
    Direction,
    HostEvent,
    HostEventKind,
    JointMode,
    Material,
    Model,
    ModuleDef,
    ModuleKind,
    Parameters,
    Pose,
    RigidMode,
    TerrainPiece,
    TerrainShape,
    World,
    WorldConfig,
    WorldStats,
    __version__,
    atron_cell_orientation,
    atron_cell_position,
    atron_orientation,
    atron_orientation_names,
    default_parameters,
    embedded_parameter_files,
    known_module_types,
    load_parameters,
    material_names,
    mtran_cell_position,
    mtran_orientation,
    mtran_orientation_names,
    parse_description,
    parse_parameters,
    terrain_height,
    validate,
)
from .errors import ControllerError, DescriptionError, Error, PhysicsError
from .robots import bundled_robots, find_description, load, millipede, millipede_xml
from .sim import ControllerOverrideWarning, ModuleHandle, Simulation

__all__ = [
    "ATRON_UNIT",
    "CollisionShape",
    "CommConfig",
    "CommCounters",
    "Connection",
    "ConnectionDef",
    "ConnectorState",
    "ControllerError",
    "DescriptionError",
    "Direction",
    "Error",
    "HostEvent",
    "HostEventKind",
    "JointMode",
    "Material",
    "Model",
    "ModuleDef",
    "ModuleHandle",
    "PhysicsError",
    "ModuleKind",
    "MTRAN_CELL",
    "Parameters",
    "default_parameters",
    "embedded_parameter_files",
    "load_parameters",
    "parse_parameters",
    "Pose",
    "RigidMode",
    "Simulation",
    "TerrainPiece",
    "TerrainShape",
    "terrain_height",
    "ControllerOverrideWarning",
    "World",
    "WorldConfig",
    "WorldStats",
    "__version__",
    "atron_cell_orientation",
    "atron_cell_position",
    "atron_orientation",
    "atron_orientation_names",
    "bundled_robots",
    "find_description",
    "known_module_types",
    "load",
    "material_names",
    "millipede",
    "millipede_xml",
    "mtran_cell_position",
    "mtran_orientation",
    "mtran_orientation_names",
    "parse_description",
    "validate",
]
