//! Scenes (`aerie::scene`): mesh files, part volumes and masses, and the mission's side of a
//! scene (checks at their keys, site and fleet rules). Scene files through the planner and the
//! physics: `tests/assembly/`.

mod mesh;
mod mission;
mod volume;
