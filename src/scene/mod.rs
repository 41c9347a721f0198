//! Scene files: the structure to build and its environment, in TOML.
//!
//! The format is shared with the mission stage (stock and assembly locations, UAVs, durations).
//! Units are metres, kilograms and seconds; `z` points up and gravity pulls along `-z`.
//! `problems/README.md` documents every key; `problems/arcas11/scene.toml` is a full example.
//!
//! ```toml
//! name = "two boxes"
//! [ground]
//! friction = 0.8
//! [[part]]
//! name = "base"
//! shape = { box = [0.2, 0.2, 0.1] }
//! position = [0.0, 0.0, 0.05]
//! mass = 0.5
//! [[part]]
//! name = "top"
//! shape = { box = [0.1, 0.1, 0.1] }
//! position = [0.0, 0.0, 0.15]
//! density = 400.0
//! ```
//!
//! Every error names the file, the line and the column of the offending key.

mod error;
pub mod mesh;
mod mission;
mod reader;
mod site;
mod volume;

use crate::memory::MemoryLimit;
pub use error::{NotAMission, SceneError};
use mesh::MeshData;
pub use mission::is_identifier;
use nalgebra::{Isometry3, Point3, Vector3};
pub use site::{FleetRule, MAX_FLEET, MAX_PARTS, SiteRule};
use std::collections::HashMap;
use std::path::Path;
use std::time::Duration;
pub(crate) use volume::{Unbuilt, decompose, hull, simplified};

/// A validated scene: parts in their final poses plus the environment around them.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The file the scene was read from (as given to [`parse`]) and its text: errors found
    /// while planning point into it.
    pub file: String,
    pub text: String,
    pub name: String,
    /// Gravity's magnitude in m/s², pulling along `-z`.
    pub gravity: f64,
    pub ground: Ground,
    /// The `[planner]` table: tolerances and limits of the assembly planner.
    pub assembly: AssemblySettings,
    /// The `[durations]` table; a mission needs it.
    pub durations: Option<Durations>,
    pub locations: Vec<Location>,
    pub uavs: Vec<Uav>,
    pub parts: Vec<Part>,
    /// The time already spent on the scene against its `[planner] time_limit`, which bounds
    /// all the work on it together: reading it, meshes included (set by the reader; zero for
    /// a scene built in code), and what a caller that runs several stages on it adds (`aerie
    /// assemble --check` adds the planning before the replay). Each stage has what is left.
    pub time_spent: Duration,
}

#[derive(Debug, Clone, Copy)]
pub struct Ground {
    /// Height of the ground plane.
    pub height: f64,
    pub friction: f64,
}

/// A way a UAV can take a part out of the structure: straight up, or sideways along an axis
/// (until it clears the structure, then up).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    Up,
    PlusX,
    MinusX,
    PlusY,
    MinusY,
}

impl Direction {
    /// The names used in scene files: `up`, `+x`, `-x`, `+y`, `-y`.
    pub fn name(self) -> &'static str {
        match self {
            Direction::Up => "up",
            Direction::PlusX => "+x",
            Direction::MinusX => "-x",
            Direction::PlusY => "+y",
            Direction::MinusY => "-y",
        }
    }

    pub fn from_name(name: &str) -> Option<Direction> {
        [
            Direction::Up,
            Direction::PlusX,
            Direction::MinusX,
            Direction::PlusY,
            Direction::MinusY,
        ]
        .into_iter()
        .find(|d| d.name() == name)
    }

    /// Unit vector of the motion.
    pub fn vector(self) -> Vector3<f64> {
        match self {
            Direction::Up => Vector3::z(),
            Direction::PlusX => Vector3::x(),
            Direction::MinusX => -Vector3::x(),
            Direction::PlusY => Vector3::y(),
            Direction::MinusY => -Vector3::y(),
        }
    }
}

/// Tolerances and limits of the assembly planner.
#[derive(Debug, Clone)]
pub struct AssemblySettings {
    /// Two parts closer than this (metres) are in contact.
    pub contact_tolerance: f64,
    /// A part that moves more than this fraction of its size (half its bounding diagonal)
    /// during a stability check is unstable.
    pub move_tolerance: f64,
    /// A part that turns more than this many degrees during a stability check is unstable.
    pub turn_tolerance: f64,
    /// Simulated seconds per stability check.
    pub sim_time: f64,
    /// Stop the disassembly search after this many stability checks ...
    pub max_checks: usize,
    /// ... or after this many seconds ...
    pub time_limit: f64,
    /// ... or once the process gained this much memory while planning (`[planner]
    /// max_memory`, MiB; by default three quarters of the machine's available memory, and
    /// below the process's address-space limit when one is set).
    pub max_memory: MemoryLimit,
    /// Removal directions, in order of preference (default: up only).
    pub directions: Vec<Direction>,
    /// Solver iterations per physics step (rapier's default 4; slender stacks creep less
    /// with 8, at twice the cost).
    pub solver_iterations: usize,
}

/// Durations of the UAV actions in seconds (the `[durations]` table, which a mission needs).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Durations {
    pub take_off: f64,
    pub pick: f64,
    pub assembly: f64,
    pub landing: f64,
    /// Two UAVs picking one part together.
    pub cooperative_pick: f64,
    /// Two UAVs placing one part together.
    pub cooperative_assembly: f64,
    /// A battery swap at the UAV's home.
    pub battery_swap: f64,
}

impl Durations {
    /// Every duration with its key in the scene file and in the problem's `duration` facts.
    pub fn iter(&self) -> [(&'static str, f64); 7] {
        [
            ("take_off", self.take_off),
            ("landing", self.landing),
            ("pick", self.pick),
            ("assembly", self.assembly),
            ("cooperative_pick", self.cooperative_pick),
            ("cooperative_assembly", self.cooperative_assembly),
            ("battery_swap", self.battery_swap),
        ]
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LocationKind {
    Stock,
    Assembly,
    Home,
}

#[derive(Debug, Clone)]
pub struct Location {
    pub id: u32,
    pub kind: LocationKind,
    pub position: Vector3<f64>,
    pub area: Option<String>,
}

impl Location {
    /// Flight time in seconds from this location to another at `speed` m/s: the straight-line
    /// (Euclidean) distance of their positions over the speed. The one travel-time rule of the
    /// mission: allocation and problem generation both use it.
    pub fn travel_time(&self, to: &Location, speed: f64) -> f64 {
        distance(&self.position, &to.position) / speed
    }
}

/// The straight-line distance in metres between two positions, which
/// [`Location::travel_time`] divides by the speed (the allocation, which keeps positions
/// rather than locations, divides the same way).
pub fn distance(from: &Vector3<f64>, to: &Vector3<f64>) -> f64 {
    (to - from).norm()
}

impl Scene {
    /// The location of an id (a scan of the list: [`Scene::location_index`] for many).
    pub fn location(&self, id: u32) -> Option<&Location> {
        self.locations.iter().find(|l| l.id == id)
    }

    /// The locations by id (the first of an id, as [`Scene::location`] finds it), for the
    /// checks that look up every UAV's home and every part's locations: scanning the list for
    /// each took 15 s with 10,000 UAVs.
    pub fn location_index(&self) -> HashMap<u32, &Location> {
        let mut index = HashMap::with_capacity(self.locations.len());
        for l in &self.locations {
            index.entry(l.id).or_insert(l);
        }
        index
    }

    /// Flight time in seconds between two locations (ids) at `speed` m/s
    /// ([`Location::travel_time`]); `None` if either id is not a location of the scene.
    pub fn travel_time(&self, from: u32, to: u32, speed: f64) -> Option<f64> {
        Some(self.location(from)?.travel_time(self.location(to)?, speed))
    }

    /// The speed of a cooperative carry by two UAVs: the slower one's.
    pub fn pair_speed(a: &Uav, b: &Uav) -> f64 {
        a.speed.min(b.speed)
    }
}

#[derive(Debug, Clone)]
pub struct Uav {
    pub name: String,
    /// Location id of its home.
    pub home: u32,
    /// Payload in kilograms.
    pub payload: f64,
    /// Cruise speed in m/s.
    pub speed: f64,
    /// Battery capacity in the mission's units.
    pub battery: f64,
}

/// The geometry of a part, in its own frame (origin at the part's pose).
#[derive(Debug, Clone)]
pub enum PartShape {
    /// A box of the given full sizes along x, y, z, centred on the origin.
    Box(Vector3<f64>),
    /// A cylinder along the local z axis, centred on the origin.
    Cylinder { radius: f64, height: f64 },
    /// The convex hull of these points.
    Hull(Vec<Point3<f64>>),
    /// A triangle mesh, used by its convex hull or split into convex pieces.
    Mesh { mesh: MeshData, decompose: bool },
}

#[derive(Debug, Clone)]
pub struct Part {
    pub name: String,
    pub shape: PartShape,
    /// Final pose in the structure.
    pub pose: Isometry3<f64>,
    /// Kilograms: as the scene gives it, or its density times the shape's
    /// [volume](PartShape::volume) (density 1000 kg/m³ when the scene gives neither).
    pub mass: f64,
    pub friction: f64,
    /// Where the UAV grips the part, in the part's frame (default: the centre of its top face).
    pub grip: Option<Point3<f64>>,
    /// Stock location id where the part waits.
    pub stock: Option<u32>,
    /// Assembly location id where a UAV places it.
    pub assembly_location: Option<u32>,
    /// Where the part is defined in the scene's text (its `name`, or the `[structure]` OBJ
    /// file it comes from).
    pub span: Option<std::ops::Range<usize>>,
}

impl Scene {
    /// The mesh files its parts were read from, each once: inputs of a command as much as the
    /// scene file, which no output may overwrite.
    pub fn mesh_files(&self) -> Vec<&Path> {
        let mut files: Vec<&Path> = Vec::new();
        for p in &self.parts {
            if let PartShape::Mesh { mesh, .. } = &p.shape
                && let Some(f) = mesh.file.as_deref()
                && !files.contains(&f)
            {
                files.push(f);
            }
        }
        files
    }

    /// An error about part `index` at its place in the scene's text, with `code`; `None` for a
    /// part without one (a scene built in code).
    pub fn part_input_error(
        &self,
        index: usize,
        code: &'static str,
        message: impl Into<String>,
    ) -> Option<crate::error::InputError> {
        let span = self.parts.get(index)?.span.clone()?;
        Some(crate::error::InputError::new(
            code, &self.file, &self.text, span, message,
        ))
    }
}

impl Part {
    /// Where the UAV grips the part, in its own frame: the `grip` given in the scene, or the
    /// centre of the top of its shape.
    pub fn grip_point(&self) -> Point3<f64> {
        if let Some(g) = self.grip {
            return g;
        }
        let top_centre = |points: &mut dyn Iterator<Item = Point3<f64>>| {
            let (mut lo, mut hi) = (Vector3::repeat(f64::MAX), Vector3::repeat(f64::MIN));
            for p in points {
                lo = lo.inf(&p.coords);
                hi = hi.sup(&p.coords);
            }
            Point3::new((lo.x + hi.x) / 2.0, (lo.y + hi.y) / 2.0, hi.z)
        };
        match &self.shape {
            PartShape::Box(size) => Point3::new(0.0, 0.0, size.z / 2.0),
            PartShape::Cylinder { height, .. } => Point3::new(0.0, 0.0, height / 2.0),
            PartShape::Hull(points) => top_centre(&mut points.iter().copied()),
            PartShape::Mesh { mesh, .. } => top_centre(&mut mesh.vertices.iter().copied()),
        }
    }
}

impl Default for AssemblySettings {
    fn default() -> Self {
        AssemblySettings {
            contact_tolerance: 1e-3,
            move_tolerance: 0.05,
            turn_tolerance: 3.0,
            sim_time: 1.0,
            max_checks: 20_000,
            time_limit: 600.0,
            max_memory: MemoryLimit::Auto,
            directions: vec![Direction::Up],
            solver_iterations: 4,
        }
    }
}

/// The text of the embedded default scene, the paper's example (Fig. 1 and 2): 11 boxes,
/// 26 locations, 4 UAVs (`problems/arcas11/scene.toml`).
pub const ARCAS11: &str = include_str!("../../problems/arcas11/scene.toml");

/// The embedded default scene, read: what `aerie assemble` plans without a scene file.
pub fn arcas11() -> Scene {
    parse(
        ARCAS11,
        "problems/arcas11/scene.toml (embedded)",
        ".".as_ref(),
    )
    .expect("the embedded arcas11 scene reads (tested)")
}

/// The embedded default scene, read for a mission (see [`parse_mission`]).
pub fn arcas11_mission() -> Scene {
    parse_mission(
        ARCAS11,
        "problems/arcas11/scene.toml (embedded)",
        ".".as_ref(),
    )
    .expect("the embedded arcas11 scene is a complete mission (tested)")
}

/// Reads and validates a scene file; meshes are resolved relative to its folder.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    let (text, file, dir) = read_file(path)?;
    parse(&text, &file, &dir)
}

/// Reads a scene file for a mission: [`load`], then every check of [`Scene::check_mission`],
/// each error pointing at its key in the file.
pub fn load_mission(path: &Path) -> Result<Scene, SceneError> {
    let (text, file, dir) = read_file(path)?;
    parse_mission(&text, &file, &dir)
}

fn read_file(path: &Path) -> Result<(String, String, std::path::PathBuf), SceneError> {
    let text = crate::input::read_to_string(path).map_err(|error| SceneError::Io {
        path: path.display().to_string(),
        error,
    })?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    Ok((text, path.display().to_string(), dir))
}

/// Parses a scene from text; `file` names it in errors, `dir` resolves mesh paths. The fields
/// of a mission are checked where they are given (location kinds and references, `[site]` and
/// `[fleet]`); [`parse_mission`] also requires them.
pub fn parse(text: &str, file: &str, dir: &Path) -> Result<Scene, SceneError> {
    reader::read(text, file, dir, false)
}

/// Parses a scene for a mission: [`parse`], then every check of [`Scene::check_mission`], each
/// error pointing at its key in the text.
pub fn parse_mission(text: &str, file: &str, dir: &Path) -> Result<Scene, SceneError> {
    reader::read(text, file, dir, true)
}
