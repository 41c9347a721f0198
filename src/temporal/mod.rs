//! Time: schedules of timed plans (SHOP2's convention: start and duration are the last two
//! arguments of each timed primitive) and their PDDL 2.1 form.

pub mod mtp;
pub mod read;
pub mod schedule;
pub mod validate;

pub use read::Layout;
pub use schedule::{Schedule, ScheduleError, StepProblem, TimedStep, timed_args};
