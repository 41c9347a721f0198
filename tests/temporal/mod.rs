//! Multi-Timeline Preprocessing, timed plans, plan validation and the Gantt chart
//! (`aerie::temporal`, `aerie::report`), and the ARCAS mission domain planned with them.

mod exclusive;
mod fuzz;
mod gantt;
mod gantt_text;
mod mtp;
mod plan;
mod plan_files;
mod refutations;
mod schedule;
mod uav_assembly;
mod validate;
