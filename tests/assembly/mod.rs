//! The assembly planner (`aerie::assembly`) on scenes against the real physics. Scene files on
//! their own: `tests/scene/`.

mod arcas;
mod codes;
mod hardening;
mod physics;
mod props;
mod ranking;
mod replay;
mod rest;
mod scaling;
mod statics;
mod touching;
