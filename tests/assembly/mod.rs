//! Scenes (`aerie::scene`) and the assembly planner (`aerie::assembly`) against the real physics.

mod arcas;
mod codes;
mod hardening;
mod physics;
mod props;
mod replay;
mod scaling;
mod statics;
