//! Reports drawn from plans: the Gantt chart of a schedule.

pub mod gantt;
