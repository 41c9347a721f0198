//! Errors of reading a scene: one variant per failure, each naming the file, and the line and
//! column where the file has them.

use super::LocationKind;
use crate::error::InputError;
use miette::Diagnostic;
use thiserror::Error;

#[derive(Debug, Error, Diagnostic)]
pub enum SceneError {
    /// The scene file could not be read (missing, not a file, too large, not text, refused by
    /// the operating system: `error` says which).
    #[error("{path}: {}", error.reason())]
    #[diagnostic(code(aerie::scene::io))]
    Io {
        path: String,
        #[source]
        error: crate::input::ReadError,
    },

    /// A key is malformed, out of range or inconsistent (or a mesh it names cannot be read).
    #[error(transparent)]
    #[diagnostic(transparent)]
    Input(Box<InputError>),

    /// The scene's `[planner] time_limit` passed while reading it (a mesh too large for it):
    /// a limit, not a fault of the file.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Limit(Box<InputError>),

    /// A scene built in code that cannot run as a mission (`Scene::check_mission`); a scene
    /// read from a file reports the same failures as `Input`, at their keys.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Mission(NotAMission),

    /// A fleet of more UAVs than are planned (`Scene::with_fleet`, `--uavs`).
    #[error("a fleet of {uavs} UAVs: at most {max} are planned")]
    #[diagnostic(
        code(aerie::scene::fleet_too_large),
        help("ask for at most {max} UAVs")
    )]
    FleetTooLarge { uavs: usize, max: usize },

    /// A fleet of no UAVs (`Scene::with_fleet(0)`, `--uavs 0`).
    #[error("a fleet needs at least one UAV")]
    #[diagnostic(code(aerie::scene::empty_fleet), help("ask for one UAV or more"))]
    EmptyFleet,

    /// A fleet to make from a scene that has no UAV to copy (`Scene::with_fleet`).
    #[error("the scene has no UAVs to make a fleet of {uavs} from")]
    #[diagnostic(
        code(aerie::scene::no_uavs_to_copy),
        help("give the scene a `[[uav]]` table or a `[fleet]`: the new UAVs copy its UAVs")
    )]
    NoUavsToCopy { uavs: usize },

    /// The new homes of a fleet need location ids past the largest there is, 4294967295
    /// (`Scene::with_fleet`).
    #[error(
        "no location ids are left for the {homes} new homes: the scene's largest id is \
         {largest}, and ids go up to 4294967295"
    )]
    #[diagnostic(
        code(aerie::scene::no_location_ids),
        help("number the scene's locations from 1 up")
    )]
    NoLocationIds { homes: usize, largest: u32 },

    /// The scene parsed but lists no part.
    #[error("{file}: the scene has no parts")]
    #[diagnostic(
        code(aerie::scene::no_parts),
        help("add `[[part]]` tables or a `[structure]` OBJ file")
    )]
    NoParts { file: String },
}

/// Builds a [`SceneError::Input`] for a byte range of the scene's text.
pub(crate) fn input_error(
    file: &str,
    text: &str,
    span: std::ops::Range<usize>,
    message: impl Into<String>,
) -> SceneError {
    SceneError::Input(Box::new(InputError::new(
        "aerie::scene::input",
        file,
        text,
        span,
        message,
    )))
}

/// Builds a [`SceneError::Limit`] for the mesh key at `span` of the scene's text.
pub(crate) fn limit_error(
    file: &str,
    text: &str,
    span: std::ops::Range<usize>,
    message: impl Into<String>,
) -> SceneError {
    SceneError::Limit(Box::new(InputError::new(
        "aerie::scene::time_limit",
        file,
        text,
        span,
        message,
    )))
}

/// Why a scene cannot run as a mission ([`crate::scene::Scene::check_mission`]): each failure
/// with its code and the names, ids and keys it is about. A scene read from a file reports
/// the same failures as [`SceneError::Input`], at their keys, with the same codes.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum NotAMission {
    #[error("the scene has no UAVs: a mission needs `[[uav]]` tables or a `[fleet]`")]
    NoUavs,

    #[error(
        "the scene has no `[durations]` table (take_off, pick, assembly, landing, \
         cooperative_pick, cooperative_assembly, battery_swap): a mission needs it"
    )]
    NoDurations,

    /// A part's or a UAV's name that JSHOP2 cannot read as a constant.
    #[error(
        "{what} name `{name}` is not a JSHOP2 identifier: it must start with a letter or `_`, \
         go on with letters, digits, `_` or `-`, and not be a reserved word such as `nil`"
    )]
    BadName {
        /// `part` or `UAV`.
        what: &'static str,
        name: String,
    },

    /// Two names (parts and UAVs together) equal when lower-cased.
    #[error(
        "{what} `{name}` and {first_what} `{first}` are the same name to JSHOP2, which \
         lower-cases names: rename one"
    )]
    NameCollision {
        /// `part` or `UAV`, of `name` and of `first`.
        what: &'static str,
        name: String,
        first_what: &'static str,
        first: String,
    },

    /// A part without its stock or its assembly location.
    #[error(
        "part `{part}` has no `{key}`: a mission needs the {} location of every part (or a \
         `[site]` table that generates them)",
        if *.key == "stock" { "stock" } else { "assembly" }
    )]
    NoLocation {
        part: String,
        /// `stock` or `assembly_location`.
        key: &'static str,
    },

    /// Two parts with one assembly location.
    #[error(
        "parts `{first}` and `{part}` share the assembly location {location}: each part needs \
         its own"
    )]
    SharedAssemblyLocation {
        first: String,
        part: String,
        location: u32,
    },

    /// A UAV's home that is not a home location (a scene built in code).
    #[error("UAV `{uav}`: its home {home} is not a home location")]
    NotAHome { uav: String, home: u32 },

    /// A part's stock or assembly location that is not a location of that kind (a scene built
    /// in code).
    #[error("part `{part}`: location {location} is not a {kind:?} location")]
    WrongLocation {
        part: String,
        location: u32,
        kind: LocationKind,
    },
}

impl NotAMission {
    /// The stable code, the same whether the scene was read from a file or built in code.
    pub(crate) fn static_code(&self) -> &'static str {
        match self {
            NotAMission::NoUavs => "aerie::scene::no_uavs",
            NotAMission::NoDurations => "aerie::scene::no_durations",
            NotAMission::BadName { .. } => "aerie::scene::bad_name",
            NotAMission::NameCollision { .. } => "aerie::scene::name_collision",
            NotAMission::NoLocation { .. } => "aerie::scene::no_location",
            NotAMission::SharedAssemblyLocation { .. } => "aerie::scene::shared_assembly_location",
            NotAMission::NotAHome { .. } | NotAMission::WrongLocation { .. } => {
                "aerie::scene::bad_reference"
            }
        }
    }
}

impl Diagnostic for NotAMission {
    fn code<'a>(&'a self) -> Option<Box<dyn std::fmt::Display + 'a>> {
        Some(Box::new(self.static_code()))
    }

    fn help<'a>(&'a self) -> Option<Box<dyn std::fmt::Display + 'a>> {
        let help = match self {
            NotAMission::NoUavs => {
                "give the scene `[[uav]]` tables, or a `[fleet]` table that makes them"
            }
            NotAMission::NoDurations => {
                "copy the `[durations]` table of problems/arcas11/scene.toml and adjust it"
            }
            NotAMission::BadName { .. } => "rename it, e.g. `Box_1` for `Box 1`",
            NotAMission::NameCollision { .. } => "rename one of the two",
            NotAMission::NoLocation { .. } => {
                "give the part the id of a location of that kind, or add a `[site]` table"
            }
            NotAMission::SharedAssemblyLocation { .. } => {
                "give each part its own assembly location"
            }
            NotAMission::NotAHome { .. } | NotAMission::WrongLocation { .. } => {
                "give the id of a location of the kind named (`Scene::locations`)"
            }
        };
        Some(Box::new(help))
    }
}
