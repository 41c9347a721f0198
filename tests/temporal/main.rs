//! Multi-Timeline Preprocessing, timed plans, plan validation and the Gantt chart
//! (`aerie::temporal`, `aerie::report`).

mod gantt;
mod mtp;
mod plan;
mod validate;
