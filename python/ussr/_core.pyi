"""
ussr core: ODE world, module models, descriptions (private; use the ussr package).
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import types
import typing
__all__: list[str] = ['ATRON_UNIT', 'CollisionShape', 'Comm', 'CommConfig', 'CommCounters', 'Connection', 'ConnectionDef', 'ConnectorGeometry', 'ConnectorState', 'ControllerError', 'DIRECT_ALWAYS', 'ControllerHost', 'DescriptionError', 'FieldInfo', 'Direction', 'Error', 'HostConfig', 'HostEvent', 'HostEventKind', 'HostTimings', 'JointMode', 'MTRAN_CELL', 'Material', 'Model', 'ModuleDef', 'ModuleKind', 'Packet', 'Parameters', 'PartShape', 'PhysicsError', 'Pose', 'RADIO_CHANNEL', 'RigidMode', 'SourceRef', 'StepTimings', 'MAX_HEIGHTFIELD_SAMPLES', 'MAX_HEIGHTFIELD_SIDE', 'MAX_TERRAIN_PIECES', 'MAX_TERRAIN_SAMPLES', 'TerrainPiece', 'TerrainShape', 'World', 'WorldConfig', 'WorldStats', 'apply_world_preset', 'atron_cell_orientation', 'atron_cell_position', 'atron_orientation', 'atron_orientation_names', 'build_id', 'default_parameters', 'embedded_parameter_files', 'known_module_types', 'load_description', 'load_parameters', 'material_by_name', 'material_names', 'mtran_cell_position', 'mtran_orientation', 'mtran_orientation_names', 'parameter_fields', 'parse_description', 'parse_parameters', 'protocol', 'terrain_height', 'validate']
# the wire codec (cpp/bindings/protocol.cpp), a submodule: a single-file stub cannot hold its own stub
protocol: types.ModuleType
class Error(Exception):
    pass
class DescriptionError(Error):
    pass
class PhysicsError(Error):
    pass
class ControllerError(Error):
    pass
class RigidMode:
    """
    Members:
    
      merge
    
      fixed_joint
    """
    __members__: typing.ClassVar[dict[str, RigidMode]]
    fixed_joint: typing.ClassVar[RigidMode]
    merge: typing.ClassVar[RigidMode]
    @typing.overload
    def __eq__(self, other: RigidMode) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: RigidMode) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class CollisionShape:
    """
    Members:
    
      convex
    
      mesh
    """
    __members__: typing.ClassVar[dict[str, CollisionShape]]
    convex: typing.ClassVar[CollisionShape]
    mesh: typing.ClassVar[CollisionShape]
    @typing.overload
    def __eq__(self, other: CollisionShape) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: CollisionShape) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class Direction:
    """
    Members:
    
      shortest
    
      positive
    
      negative
    """
    __members__: typing.ClassVar[dict[str, Direction]]
    negative: typing.ClassVar[Direction]
    positive: typing.ClassVar[Direction]
    shortest: typing.ClassVar[Direction]
    @typing.overload
    def __eq__(self, other: Direction) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: Direction) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class JointMode:
    """
    Members:
    
      hold
    
      position
    
      velocity
    
      off
    """
    __members__: typing.ClassVar[dict[str, JointMode]]
    hold: typing.ClassVar[JointMode]
    off: typing.ClassVar[JointMode]
    position: typing.ClassVar[JointMode]
    velocity: typing.ClassVar[JointMode]
    @typing.overload
    def __eq__(self, other: JointMode) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: JointMode) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class ModuleKind:
    """
    Members:
    
      atron
    
      mtran
    """
    __members__: typing.ClassVar[dict[str, ModuleKind]]
    atron: typing.ClassVar[ModuleKind]
    mtran: typing.ClassVar[ModuleKind]
    @typing.overload
    def __eq__(self, other: ModuleKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: ModuleKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class ConnectorState:
    """
    Members:
    
      idle
    
      connecting
    
      connected
    
      disconnecting
    """
    __members__: typing.ClassVar[dict[str, ConnectorState]]
    connected: typing.ClassVar[ConnectorState]
    connecting: typing.ClassVar[ConnectorState]
    disconnecting: typing.ClassVar[ConnectorState]
    idle: typing.ClassVar[ConnectorState]
    @typing.overload
    def __eq__(self, other: ConnectorState) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: ConnectorState) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class Material:
    name: str
    def __init__(self) -> None:
        ...
    @property
    def bounce(self) -> float:
        ...
    @bounce.setter
    def bounce(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def friction(self) -> float:
        ...
    @friction.setter
    def friction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
# --- generated by scripts/generate_parameters.py from ussr/parameter_fields.h: do not edit ---
class WorldConfig:
    """Physics settings of a world; WorldConfig() is the calibrated default, WorldConfig(other) a copy."""
    ground: Material
    rigid: RigidMode
    shape: CollisionShape
    dt: float
    """Physics step. [s], in [1e-06, 0.05]."""
    solver_iterations: int
    """Least QuickStep iterations, for islands solved iteratively. [-], in [1, 1000]."""
    iterations_per_row: float
    """QuickStep iterations per constraint row of the largest such island, if more than solver_iterations. [-], in [0, 10]."""
    direct_max_rows: int
    """Islands with at most this many constraint rows use ODE's direct solver (dWorldStep); 0: QuickStep only. [-], in [0, 100000]."""
    solver_sor: float
    """QuickStep successive over-relaxation factor. [-], in [0.1, 2]."""
    erp: float
    """Global error reduction parameter. [-], in [0, 1]."""
    cfm: float
    """Global constraint force mixing. [-], in [0, 1]."""
    gravity: float
    """Gravity magnitude along -z. [m/s^2], in [-1000, 1000]."""
    module_friction: float
    """Coulomb friction between parts of different modules. [-], in [0, inf]."""
    linear_damping: float
    """ODE linear damping scale per step. [-], in [0, 1]."""
    angular_damping: float
    """ODE angular damping scale per step. [-], in [0, 1]."""
    linear_velocity_factor: float
    """Every body's linear velocity times this after each step (USSR's world damping; 1: off). [-], in [0, 1]."""
    angular_velocity_factor: float
    """The same for angular velocity (1: off). [-], in [0, 1]."""
    max_contacts: int
    """Contact points per colliding geom pair. [-], in [1, 16]."""
    contact_surface_layer: float
    """Depth a contact may sink before it pushes back. [m], in [0, 0.01]."""
    infer_range: float
    """Modules farther apart in the description are not checked for initial connections. [m], in [0, 1]."""
    infer_tolerance: float
    """Male and female connectors closer than this at the start are latched. [m], in [0, 0.05]."""
    partner_range: float
    """Modules whose centres are farther apart are not searched for a connector's mating partner. [m], in [0, 1]."""
    proximity_backoff: float
    """A proximity ray starts this far inside the connector, so that a touching surface reads 0. [m], in [0, 0.05]."""
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, other: WorldConfig) -> None:
        ...
class CommConfig:
    """The IR and radio model; CommConfig() is the calibrated default, CommConfig(other) a copy."""
    ir_range: float
    """Largest distance between facing connectors that still hear each other. [m], in [0, 1]."""
    ir_cone_deg: float
    """Full opening angle: connector normals within half of it from facing. [deg], in [0, 360]."""
    baud: float
    """Bit rate of every channel. [bit/s], in [1, inf]."""
    bits_per_byte: int
    """Bits on the line per payload byte (start, 8 data, stop). [-], in [1, 64]."""
    tx_queue_bytes: int
    """Transmit queue of a channel; a packet that would overflow it is dropped. [bytes], in [1, 65535]."""
    rx_packets: int
    """Receive buffer of a channel; packets beyond it are dropped. [packets], in [1, 25]."""
    ir_loss: float
    """Default probability that a received IR packet is lost. [-], in [0, 1]."""
    radio_loss: float
    """Probability that a received radio packet is lost. [-], in [0, 1]."""
    radio: bool
    """Modules have the broadcast radio. [-], in [0, 1]."""
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, other: CommConfig) -> None:
        ...
# --- end of generated ---
class FieldInfo:
    """One numeric parameter field (cpp/ussr/include/ussr/parameter_fields.h)."""
    @property
    def key(self) -> str:
        ...
    @property
    def type(self) -> str:
        ...
    @property
    def lo(self) -> float:
        ...
    @property
    def hi(self) -> float:
        ...
    @property
    def unit(self) -> str:
        ...
    @property
    def doc(self) -> str:
        ...
class Parameters:
    comm: CommConfig
    world: WorldConfig
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def get(self, key: str) -> float:
        ...
    def keys(self) -> list[str]:
        ...
    def set(self, key: str, value: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def materials(self) -> list[Material]:
        ...
    @property
    def sources(self) -> list[str]:
        ...
class Pose:
    @typing.overload
    def __init__(self) -> None:
        ...
    @typing.overload
    def __init__(self, pos: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], rot: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 1]"]) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def pos(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @pos.setter
    def pos(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def rot(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @rot.setter
    def rot(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[4, 1]"]) -> None:
        ...
class SourceRef:
    @property
    def file(self) -> str:
        ...
    @property
    def line(self) -> int:
        ...
class ModuleDef:
    behaviour: str
    controller: str
    controller_args: str
    legacy_type: bool
    name: str
    pin: str
    pose: Pose
    robot: str
    type: str
    def __init__(self) -> None:
        ...
    @property
    def ir_loss(self) -> list[float]:
        ...
    @ir_loss.setter
    def ir_loss(self, arg0: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
    @property
    def joint_angle(self) -> float:
        ...
    @joint_angle.setter
    def joint_angle(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def joint_angle_1(self) -> float:
        ...
    @joint_angle_1.setter
    def joint_angle_1(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def labels(self) -> list[str]:
        ...
    @labels.setter
    def labels(self, arg0: collections.abc.Sequence[str]) -> None:
        ...
    @property
    def where(self) -> SourceRef:
        ...
class ConnectionDef:
    def __init__(self, a: typing.SupportsInt | typing.SupportsIndex, ca: typing.SupportsInt | typing.SupportsIndex, b: typing.SupportsInt | typing.SupportsIndex, cb: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def a(self) -> int:
        ...
    @a.setter
    def a(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def b(self) -> int:
        ...
    @b.setter
    def b(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def ca(self) -> int:
        ...
    @ca.setter
    def ca(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def cb(self) -> int:
        ...
    @cb.setter
    def cb(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class TerrainShape:
    """
    Members:
    
      box
    
      wedge
    
      heightfield
    """
    __members__: typing.ClassVar[dict[str, TerrainShape]]
    box: typing.ClassVar[TerrainShape]
    heightfield: typing.ClassVar[TerrainShape]
    wedge: typing.ClassVar[TerrainShape]
    @typing.overload
    def __eq__(self, other: TerrainShape) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: TerrainShape) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class TerrainPiece:
    cols: int
    element: str
    material: Material
    name: str
    pose: Pose
    rows: int
    shape: TerrainShape
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def heights(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @heights.setter
    def heights(self, arg0: collections.abc.Sequence[typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
    @property
    def size(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @size.setter
    def size(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def where(self) -> SourceRef:
        ...
class Model:
    comm: CommConfig
    infer_connections: bool
    params: Parameters
    source: str
    world: WorldConfig
    def __init__(self) -> None:
        ...
    def find_module(self, name: str) -> int:
        ...
    @property
    def connections(self) -> list[ConnectionDef]:
        ...
    @connections.setter
    def connections(self, arg0: collections.abc.Sequence[ConnectionDef]) -> None:
        ...
    @property
    def duration(self) -> float:
        ...
    @duration.setter
    def duration(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def modules(self) -> list[ModuleDef]:
        ...
    @modules.setter
    def modules(self, arg0: collections.abc.Sequence[ModuleDef]) -> None:
        ...
    @property
    def seed(self) -> int:
        ...
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def terrain(self) -> list[TerrainPiece]:
        ...
    @terrain.setter
    def terrain(self, arg0: collections.abc.Sequence[TerrainPiece]) -> None:
        ...
class StepTimings:
    """Wall time spent in World.step since reset [s], by stage."""
    @property
    def collision(self) -> float:
        ...
    @property
    def recording(self) -> float:
        ...
    @property
    def solver(self) -> float:
        ...
    @property
    def total(self) -> float:
        ...
class HostTimings:
    """Wall time the controller host spent outside World.step [s]."""
    @property
    def comm(self) -> float:
        ...
    @property
    def controllers(self) -> float:
        ...
    @property
    def turns(self) -> int:
        ...
class WorldStats:
    @property
    def bodies(self) -> int:
        ...
    @property
    def connect_failures(self) -> int:
        ...
    @property
    def connects(self) -> int:
        ...
    @property
    def contacts(self) -> int:
        ...
    @property
    def contacts_total(self) -> int:
        ...
    @property
    def disconnects(self) -> int:
        ...
    @property
    def joints(self) -> int:
        ...
    @property
    def ode_messages(self) -> int:
        ...
    @property
    def reclusters(self) -> int:
        ...
    @property
    def steps(self) -> int:
        ...
class Connection:
    def __repr__(self) -> str:
        ...
    @property
    def connector_a(self) -> int:
        ...
    @property
    def connector_b(self) -> int:
        ...
    @property
    def module_a(self) -> int:
        ...
    @property
    def module_b(self) -> int:
        ...
class PartShape:
    @property
    def faces(self) -> list[list[int]]:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def points(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]]:
        ...
class ConnectorGeometry:
    @property
    def male(self) -> bool:
        ...
    @property
    def normal(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @property
    def part(self) -> int:
        ...
    @property
    def pos(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
class World:
    def __init__(self, model: Model, seed: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    @typing.overload
    def center_of_mass(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @typing.overload
    def center_of_mass(self, modules: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    def connect(self, m: typing.SupportsInt | typing.SupportsIndex, c: typing.SupportsInt | typing.SupportsIndex) -> bool:
        ...
    def connections(self) -> list[Connection]:
        ...
    def connector_geometry(self, m: typing.SupportsInt | typing.SupportsIndex, c: typing.SupportsInt | typing.SupportsIndex) -> ConnectorGeometry:
        ...
    def connector_normal(self, m: typing.SupportsInt | typing.SupportsIndex, c: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    def connector_position(self, m: typing.SupportsInt | typing.SupportsIndex, c: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    def connector_state(self, m: typing.SupportsInt | typing.SupportsIndex, c: typing.SupportsInt | typing.SupportsIndex) -> ConnectorState:
        ...
    def disconnect(self, m: typing.SupportsInt | typing.SupportsIndex, c: typing.SupportsInt | typing.SupportsIndex) -> bool:
        ...
    def is_connected(self, m: typing.SupportsInt | typing.SupportsIndex, c: typing.SupportsInt | typing.SupportsIndex) -> bool:
        ...
    def is_male(self, m: typing.SupportsInt | typing.SupportsIndex, c: typing.SupportsInt | typing.SupportsIndex) -> bool:
        ...
    def is_other_connector_nearby(self, m: typing.SupportsInt | typing.SupportsIndex, c: typing.SupportsInt | typing.SupportsIndex) -> bool:
        ...
    def is_rotating(self, m: typing.SupportsInt | typing.SupportsIndex, j: typing.SupportsInt | typing.SupportsIndex = 0) -> bool:
        ...
    def joint_angle(self, m: typing.SupportsInt | typing.SupportsIndex, j: typing.SupportsInt | typing.SupportsIndex = 0) -> float:
        ...
    def joint_mode(self, m: typing.SupportsInt | typing.SupportsIndex, j: typing.SupportsInt | typing.SupportsIndex = 0) -> JointMode:
        ...
    def joint_range(self, m: typing.SupportsInt | typing.SupportsIndex, j: typing.SupportsInt | typing.SupportsIndex = 0) -> tuple[float, float] | None:
        """
        (lo, hi) [rad] of a limited joint (hi - lo < 2 pi, may reach past pi), None for an unlimited one.
        """
    def joint_speed(self, m: typing.SupportsInt | typing.SupportsIndex, j: typing.SupportsInt | typing.SupportsIndex = 0) -> float:
        ...
    def keep_frames(self, interval: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def module_index(self, name: str) -> int:
        ...
    def module_kind(self, m: typing.SupportsInt | typing.SupportsIndex) -> ModuleKind:
        ...
    def module_name(self, m: typing.SupportsInt | typing.SupportsIndex) -> str:
        ...
    def module_pose(self, m: typing.SupportsInt | typing.SupportsIndex) -> Pose:
        ...
    def module_velocity(self, m: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    def num_connectors(self, m: typing.SupportsInt | typing.SupportsIndex) -> int:
        ...
    def num_joints(self, m: typing.SupportsInt | typing.SupportsIndex) -> int:
        ...
    def num_joints_total(self) -> int:
        ...
    def num_modules(self) -> int:
        ...
    def num_parts(self, m: typing.SupportsInt | typing.SupportsIndex) -> int:
        ...
    def num_parts_total(self) -> int:
        ...
    def part_pose(self, m: typing.SupportsInt | typing.SupportsIndex, p: typing.SupportsInt | typing.SupportsIndex) -> Pose:
        ...
    def part_shape(self, m: typing.SupportsInt | typing.SupportsIndex, p: typing.SupportsInt | typing.SupportsIndex) -> PartShape:
        ...
    def power_off(self, m: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def proximity(self, m: typing.SupportsInt | typing.SupportsIndex, c: typing.SupportsInt | typing.SupportsIndex, range: typing.SupportsFloat | typing.SupportsIndex = 0.3) -> float:
        ...
    def reset(self, seed: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def rotate_continuous(self, m: typing.SupportsInt | typing.SupportsIndex, speed: typing.SupportsFloat | typing.SupportsIndex, j: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    def rotate_to(self, m: typing.SupportsInt | typing.SupportsIndex, angle: typing.SupportsFloat | typing.SupportsIndex, dir: Direction = ..., j: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    def set_behaviour(self, m: typing.SupportsInt | typing.SupportsIndex, spec: str) -> None:
        ...
    def state_hash(self) -> int:
        ...
    def stats(self) -> WorldStats:
        ...
    def timings(self) -> StepTimings:
        ...
    def step(self, n: typing.SupportsInt | typing.SupportsIndex = 1) -> None:
        ...
    def stop(self, m: typing.SupportsInt | typing.SupportsIndex, j: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    def take_frames(self) -> dict:
        """
        The frames kept since the last call as numpy arrays (time, part_pos, part_quat, joint_angle) and connection_changes, a list of (time, connected, module_a, connector_a, module_b, connector_b).
        """
    def push(self, m: typing.SupportsInt | typing.SupportsIndex, force: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"], duration: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def pushes_pending(self) -> int:
        ...
    def tilt(self, m: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    def total_mass(self) -> float:
        ...
    @property
    def dt(self) -> float:
        ...
    @property
    def joint_angles(self) -> numpy.ndarray:
        ...
    @property
    def model(self) -> Model:
        ...
    @property
    def module_positions(self) -> numpy.ndarray:
        ...
    @property
    def part_positions(self) -> numpy.ndarray:
        ...
    @property
    def part_quaternions(self) -> numpy.ndarray:
        ...
    @property
    def seed(self) -> int:
        ...
    @property
    def time(self) -> float:
        ...
    @property
    def usable(self) -> bool:
        ...
class Packet:
    @property
    def channel(self) -> int:
        ...
    @property
    def data(self) -> bytes:
        ...
    @property
    def sender(self) -> int:
        ...
    @property
    def time(self) -> float:
        ...
class CommCounters:
    def __repr__(self) -> str:
        ...
    @property
    def dropped(self) -> int:
        ...
    @property
    def received(self) -> int:
        ...
    @property
    def sent(self) -> int:
        ...
class Comm:
    def __init__(self, world: World, seed: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
        ...
    def advance(self) -> None:
        ...
    def broadcast(self, data: bytes) -> None:
        ...
    def counters(self, m: typing.SupportsInt | typing.SupportsIndex) -> CommCounters:
        ...
    def has_packets(self, m: typing.SupportsInt | typing.SupportsIndex) -> bool:
        ...
    def next_delivery(self) -> float:
        ...
    def send(self, m: typing.SupportsInt | typing.SupportsIndex, channel: typing.SupportsInt | typing.SupportsIndex, data: bytes) -> bool:
        ...
    def send_to(self, m: typing.SupportsInt | typing.SupportsIndex, data: bytes) -> None:
        ...
    def take(self, m: typing.SupportsInt | typing.SupportsIndex) -> list[Packet]:
        ...
class HostConfig:
    endpoint: str
    strict: bool
    def __init__(self) -> None:
        ...
    @property
    def proximity_range(self) -> float:
        ...
    @proximity_range.setter
    def proximity_range(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def turn_timeout(self) -> float:
        ...
    @turn_timeout.setter
    def turn_timeout(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def blocked_timeout(self) -> float:
        ...
    @blocked_timeout.setter
    def blocked_timeout(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class HostEventKind:
    """
    Members:
    
      log
    
      connected
    
      exited
    
      hung
    
      protocol
    
      refused
    """
    __members__: typing.ClassVar[dict[str, HostEventKind]]
    connected: typing.ClassVar[HostEventKind]
    exited: typing.ClassVar[HostEventKind]
    hung: typing.ClassVar[HostEventKind]
    log: typing.ClassVar[HostEventKind]
    protocol: typing.ClassVar[HostEventKind]
    refused: typing.ClassVar[HostEventKind]
    @typing.overload
    def __eq__(self, other: HostEventKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: HostEventKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class HostEvent:
    def __repr__(self) -> str:
        ...
    @property
    def fault(self) -> bool:
        ...
    @property
    def kind(self) -> HostEventKind:
        ...
    @property
    def module(self) -> int:
        ...
    @property
    def text(self) -> str:
        ...
    @property
    def time(self) -> float:
        ...
class ControllerHost:
    def __init__(self, world: World, config: HostConfig, seed: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def alive(self, m: typing.SupportsInt | typing.SupportsIndex) -> bool:
        ...
    def broadcast(self, data: bytes) -> None:
        ...
    def counters(self, m: typing.SupportsInt | typing.SupportsIndex) -> CommCounters:
        ...
    def expect(self, m: typing.SupportsInt | typing.SupportsIndex, args: str = '', token: str = '') -> None:
        ...
    def has_controller(self, m: typing.SupportsInt | typing.SupportsIndex) -> bool:
        ...
    def launch(self, m: typing.SupportsInt | typing.SupportsIndex, argv: collections.abc.Sequence[str], args: str = '') -> None:
        ...
    def missing(self) -> list[int]:
        ...
    def pid(self, m: typing.SupportsInt | typing.SupportsIndex) -> int:
        ...
    def run_until(self, t: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def send_to(self, m: typing.SupportsInt | typing.SupportsIndex, data: bytes) -> None:
        ...
    def shutdown(self) -> None:
        ...
    def take_events(self) -> list[HostEvent]:
        ...
    def turns(self, m: typing.SupportsInt | typing.SupportsIndex) -> int:
        ...
    def timings(self) -> HostTimings:
        ...
    def wait_hellos(self, timeout: typing.SupportsFloat | typing.SupportsIndex) -> bool:
        ...
    @property
    def endpoint(self) -> str:
        ...
def _bare_ode_us_per_step(world: World, steps: typing.SupportsInt | typing.SupportsIndex, same_contacts: bool = True) -> float:
    ...
def _ode_error_self_test() -> None:
    ...
def apply_world_preset(world: WorldConfig, name: str, params: Parameters) -> None:
    """Set the fields of a named world preset (e.g. 'ussr-ase') on a WorldConfig; ValueError for an unknown one."""
def atron_cell_orientation(cell: typing.Annotated[collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], "FixedSize(3)"]) -> str:
    ...
def atron_cell_position(cell: typing.Annotated[collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], "FixedSize(3)"]) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    ...
def atron_orientation(name: str) -> numpy.typing.NDArray[numpy.float64]:
    ...
def atron_orientation_names() -> list[str]:
    ...
def default_parameters() -> Parameters:
    ...
def embedded_parameter_files() -> list[tuple[str, str]]:
    ...
def known_module_types() -> list[str]:
    ...
def load_description(path: str) -> Model:
    ...
def load_parameters(path: str, base: Parameters = ...) -> Parameters:
    ...
def material_by_name(name: str) -> Material:
    ...
def material_names() -> list[str]:
    ...
def mtran_cell_position(cell: typing.Annotated[collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], "FixedSize(3)"], orientation: str = '+x+y') -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
    ...
def mtran_orientation(name: str) -> numpy.typing.NDArray[numpy.float64]:
    ...
def mtran_orientation_names() -> list[str]:
    ...
def parameter_fields() -> list[FieldInfo]:
    """Every numeric field of the world, comm, atron and mtran sections: key, type, range, unit, doc."""
def parse_description(text: str, name: str = '<string>', base_dir: str = '.') -> Model:
    ...
def parse_parameters(text: str, name: str = '<string>', base: Parameters = ...) -> Parameters:
    ...
def terrain_height(terrain: collections.abc.Sequence[TerrainPiece], x: typing.SupportsFloat | typing.SupportsIndex, y: typing.SupportsFloat | typing.SupportsIndex) -> float:
    """
    Height of the highest terrain top above (x, y) [m], or -inf where there is none.
    """
def validate(model: Model) -> None:
    ...
ATRON_UNIT: float = 0.08
DIRECT_ALWAYS: int = 100000
MAX_HEIGHTFIELD_SAMPLES: int = 262144
MAX_HEIGHTFIELD_SIDE: int = 1024
MAX_TERRAIN_PIECES: int = 10000
MAX_TERRAIN_SAMPLES: int = 1048576
build_id: str
MTRAN_CELL: float = 0.065
RADIO_CHANNEL: int = 255
__version__: str = '0.1.0'
