//! The timeline rule of `grammar/mtp.md` ([`mtp::touches`], shared with MTP's stamping) on a
//! plan's steps: a step that writes a timeline starts after every earlier step that touched it
//! has ended, a step that reads one after every earlier writer has ended; a step naming an
//! exclusive resource writes the resource's own timeline. A later start is allowed (waiting is
//! legal). Plugged into the verifier's search as a follower ([`InOrder`], [`AnyOrder`]), so a
//! decomposition whose instances conflict in time is not a proof.

use super::flaw::{NumberedStep, Overlap, TimelineAccess, TimelineOf, TimingFlaw, Wait};
use crate::htn::{
    Expected, Follow, FxHasher, Instance, Names, Ordered, PlanError, Reject, Show, Sym, Task, Term,
};
use crate::temporal::mtp;
use crate::temporal::schedule::bad_times;
use std::collections::{HashMap, HashSet};
use std::hash::{Hash, Hasher};
use std::sync::Arc;

/// The follower's refusal of an instance for its times.
fn refuse(why: TimingFlaw) -> Reject {
    Reject::Follower(Arc::new(why))
}

/// A timeline: a timeline predicate with its key, or an exclusive resource.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum Line {
    Pred(Sym, Vec<Term>),
    Busy(Term),
}

/// The latest end of a timeline's use, and the step (index into the plan file) that set it.
type Mark = (f64, usize);

/// What the timeline rule needs to know about the plan and the domain.
pub(super) struct Rule<'n> {
    /// Timeline predicates and the length of their keys.
    pub keys: HashMap<Sym, usize>,
    /// The constants that are exclusive resources.
    pub resources: HashSet<Term>,
    /// `aerie validate --mtp`: a step's duration is its cost, which the instance must have.
    pub duration_is_cost: bool,
    /// The plan file's step texts, for messages.
    pub texts: Vec<String>,
    pub names: Names<'n>,
}

/// A taken step: the old (writer, any) marks of the timelines it changed, its end, and whether
/// it started later than needed.
type Taken = (Vec<(Line, Option<Mark>, Option<Mark>)>, f64, bool);

/// Per timeline: the latest end of its writers and of every step that touched it; with an
/// undo log, as the search backtracks.
pub(super) struct Timing<'n> {
    rule: Rule<'n>,
    write: HashMap<Line, Mark>,
    any: HashMap<Line, Mark>,
    /// Per taken step: the old marks of what it changed, its end, and whether it waited.
    log: Vec<Taken>,
    /// Per plan step (index into the file) taken: what it waited for (the steps it refers to
    /// stay taken while it is).
    used: Vec<Option<Used>>,
}

/// What a taken step waited for: its end, the timelines it touched that earlier steps used
/// (each with that step and its end), and the one whose end set its start (none when it
/// starts later than needed).
#[derive(Clone)]
struct Used {
    end: f64,
    after: Vec<(Line, usize, f64)>,
    cause: Option<usize>,
}

impl<'n> Timing<'n> {
    pub fn new(rule: Rule<'n>) -> Self {
        Timing {
            rule,
            write: HashMap::new(),
            any: HashMap::new(),
            log: Vec::new(),
            used: Vec::new(),
        }
    }

    /// The latest end of the steps taken.
    pub fn makespan(&self) -> Option<f64> {
        self.log.iter().map(|l| l.1).reduce(f64::max)
    }

    /// How many steps start later than the timelines require.
    pub fn waiting(&self) -> usize {
        self.log.iter().filter(|l| l.2).count()
    }

    fn timeline(&self, l: &Line) -> TimelineOf {
        let names = self.rule.names;
        match l {
            Line::Pred(p, key) => TimelineOf::Predicate {
                predicate: names.symbols.name(*p).to_string(),
                key: key.iter().map(|a| Show(a, names).to_string()).collect(),
            },
            Line::Busy(c) => TimelineOf::Resource {
                constant: Show(c, names).to_string(),
            },
        }
    }

    /// Plan step `j` (0-based) with its text.
    fn step(&self, j: usize) -> NumberedStep {
        NumberedStep {
            number: j + 1,
            text: self.rule.texts.get(j).cloned().unwrap_or_default(),
        }
    }

    /// The dependencies a step starting at `start` would break besides the timeline `line` of
    /// step `j`: back from `j` through the steps whose ends set the starts (the steps it must
    /// follow), while they end after `start`, the other timelines they waited for that are in
    /// use after `start` (such as another part being assembled), the nearest first; at most
    /// three, and whether there are more.
    fn chain(&self, line: &Line, mut j: usize, start: f64) -> (Vec<Wait>, bool) {
        const SHOWN: usize = 3;
        let mut out = Vec::new();
        for _ in 0..self.used.len() {
            let Some(Some(u)) = self.used.get(j) else {
                break;
            };
            if u.end <= start {
                break;
            }
            for (l, k, end) in &u.after {
                if l == line || *end <= start {
                    continue;
                }
                if out.len() == SHOWN {
                    return (out, true);
                }
                out.push(Wait {
                    step: self.step(j),
                    waits_for: self.step(*k),
                    timeline: self.timeline(l),
                    until: *end,
                });
            }
            match u.cause {
                Some(c) => j = c,
                None => break,
            }
        }
        (out, false)
    }

    fn lines(&self, at: &Instance<'_>) -> Result<(Vec<Line>, Vec<Line>), PlanError> {
        let t = at.touched()?;
        let line = |(p, args): (Sym, Vec<Term>)| {
            let k = *self.rule.keys.get(&p)?;
            Some(Line::Pred(p, mtp::key(k, &args).to_vec()))
        };
        let busy = at
            .step
            .args
            .iter()
            .filter(|a| self.rule.resources.contains(*a));
        let writes = t.writes.into_iter().filter_map(line);
        let writes = writes.chain(busy.map(|a| Line::Busy(a.clone())));
        Ok(mtp::touches(t.reads.into_iter().filter_map(line), writes))
    }

    /// Takes the instance as plan step `index` (of the file) at `start` for `duration`.
    pub fn take(
        &mut self,
        at: &Instance<'_>,
        index: usize,
        (start, duration): (f64, f64),
    ) -> Result<Result<(), Reject>, PlanError> {
        let name = self.rule.names.symbols.name(at.step.name);
        if let Some(why) = bad_times(name, start, duration, start + duration) {
            return Ok(Err(refuse(TimingFlaw::BadTime(why))));
        }
        if self.rule.duration_is_cost && at.step.cost != duration {
            return Ok(Err(refuse(TimingFlaw::DurationNotCost {
                cost: at.step.cost,
                duration,
            })));
        }
        let (reads, writes) = self.lines(at)?;
        let eps = 1e-9 * start.abs().max(1.0);
        let mut earliest = 0.0f64;
        let mut after = Vec::new();
        let mut cause = None;
        let uses = writes
            .iter()
            .map(|l| (l, true, self.any.get(l)))
            .chain(reads.iter().map(|l| (l, false, self.write.get(l))));
        // every timeline whose earlier use the start overlaps, each with the step it waits for
        let mut overlaps = Vec::new();
        for (l, writes, mark) in uses {
            let Some(&(end, j)) = mark else { continue };
            if end > earliest {
                cause = Some(j);
            }
            earliest = earliest.max(end);
            after.push((l.clone(), j, end));
            if start + eps < end {
                let (chain, more) = self.chain(l, j, start + eps);
                overlaps.push(Overlap {
                    timeline: self.timeline(l),
                    access: if writes {
                        TimelineAccess::Writes
                    } else {
                        TimelineAccess::Reads
                    },
                    start,
                    other: self.step(j),
                    until: end,
                    chain,
                    more,
                });
            }
        }
        if !overlaps.is_empty() {
            return Ok(Err(refuse(TimingFlaw::Overlaps { overlaps, earliest })));
        }
        let end = start + duration;
        let mut undo = Vec::new();
        let later = |m: Option<&Mark>| m.is_none_or(|m| end >= m.0);
        for l in &writes {
            undo.push((
                l.clone(),
                self.write.get(l).copied(),
                self.any.get(l).copied(),
            ));
            if later(self.write.get(l)) {
                self.write.insert(l.clone(), (end, index));
            }
            if later(self.any.get(l)) {
                self.any.insert(l.clone(), (end, index));
            }
        }
        for l in &reads {
            undo.push((
                l.clone(),
                self.write.get(l).copied(),
                self.any.get(l).copied(),
            ));
            if later(self.any.get(l)) {
                self.any.insert(l.clone(), (end, index));
            }
        }
        let waits = start > earliest + eps;
        if self.used.len() <= index {
            self.used.resize(index + 1, None);
        }
        self.used[index] = Some(Used {
            end,
            after,
            cause: cause.filter(|_| !waits),
        });
        self.log.push((undo, end, waits));
        Ok(Ok(()))
    }

    /// A hash of the timelines' marks (their ends), equal for equal marks.
    pub fn fingerprint(&self) -> u64 {
        let one = |tag: u8, (l, m): (&Line, &Mark)| {
            let mut h = FxHasher::default();
            h.write_u8(tag);
            l.hash(&mut h);
            h.write_u64(m.0.to_bits());
            h.finish()
        };
        let w = self.write.iter().map(|e| one(0, e));
        let a = self.any.iter().map(|e| one(1, e));
        w.chain(a).fold(0, u64::wrapping_add)
    }

    pub fn untake(&mut self) {
        let (undo, _, _) = self.log.pop().expect("a taken step");
        for (l, w, a) in undo.into_iter().rev() {
            match w {
                Some(m) => self.write.insert(l.clone(), m),
                None => self.write.remove(&l),
            };
            match a {
                Some(m) => self.any.insert(l, m),
                None => self.any.remove(&l),
            };
        }
    }
}

/// Follows a totally ordered plan and checks the times of its timed steps.
pub(super) struct InOrder<'n> {
    pub inner: Ordered,
    /// Per step of the plan: its start and duration when the timelines are checked.
    pub times: Vec<Option<(f64, f64)>>,
    pub timing: Option<Timing<'n>>,
    /// Per taken step: whether the timing took it.
    timed: Vec<bool>,
}

impl<'n> InOrder<'n> {
    pub fn new(
        steps: Vec<Expected>,
        times: Vec<Option<(f64, f64)>>,
        timing: Option<Timing<'n>>,
    ) -> Self {
        InOrder {
            inner: Ordered::new(steps),
            times,
            timing,
            timed: Vec::new(),
        }
    }
}

impl Follow for InOrder<'_> {
    fn may_take(&self, task: &Task) -> bool {
        self.inner.may_take(task)
    }
    fn take(&mut self, at: &Instance<'_>) -> Result<Result<(), Reject>, PlanError> {
        if let Err(r) = self.inner.take(at)? {
            return Ok(Err(r));
        }
        let k = self.inner.taken() - 1;
        let mut timed = false;
        if let (Some(t), Some(times)) = (self.timing.as_mut(), self.times[k]) {
            if let Err(r) = t.take(at, k, times)? {
                self.inner.untake();
                return Ok(Err(r));
            }
            timed = true;
        }
        self.timed.push(timed);
        Ok(Ok(()))
    }
    fn untake(&mut self) {
        if self.timed.pop() == Some(true) {
            self.timing.as_mut().expect("timing").untake();
        }
        self.inner.untake();
    }
    fn counts(&self, task: &Task) -> bool {
        self.inner.counts(task)
    }
    fn left(&self) -> usize {
        self.inner.left()
    }
    fn complete(&self) -> bool {
        self.inner.complete()
    }
    fn fingerprint(&self) -> u64 {
        self.timing.as_ref().map_or(0, Timing::fingerprint)
    }
}

/// Follows a timed plan file (`aerie plan --format timed`): its timed steps in any order the
/// decomposition gives them (the file is sorted by start), the untimed `!!` steps it leaves out
/// in between.
pub(super) struct AnyOrder<'n> {
    pub steps: Vec<Expected>,
    pub times: Vec<(f64, f64)>,
    pub timing: Option<Timing<'n>>,
    /// The internal `!!` operators, which the file leaves out.
    pub internal: HashSet<Sym>,
    used: Vec<bool>,
    /// Per taken step: the plan step it is, or `None` for an internal one.
    stack: Vec<Option<usize>>,
}

impl<'n> AnyOrder<'n> {
    pub fn new(
        steps: Vec<Expected>,
        times: Vec<(f64, f64)>,
        timing: Option<Timing<'n>>,
        internal: HashSet<Sym>,
    ) -> Self {
        let used = vec![false; steps.len()];
        AnyOrder {
            steps,
            times,
            timing,
            internal,
            used,
            stack: Vec::new(),
        }
    }
}

impl Follow for AnyOrder<'_> {
    fn may_take(&self, task: &Task) -> bool {
        if self.internal.contains(&task.name) {
            return true;
        }
        self.steps
            .iter()
            .zip(&self.used)
            .any(|(e, used)| !used && e.name == task.name && e.fits(&task.args, true))
    }
    fn take(&mut self, at: &Instance<'_>) -> Result<Result<(), Reject>, PlanError> {
        if self.internal.contains(&at.step.name) {
            self.stack.push(None);
            return Ok(Ok(()));
        }
        let mut why = Reject::Differs;
        for i in 0..self.steps.len() {
            if self.used[i] || !self.steps[i].is(at.step) {
                continue;
            }
            if let Some(t) = self.timing.as_mut()
                && let Err(r) = t.take(at, i, self.times[i])?
            {
                why = r;
                continue;
            }
            self.used[i] = true;
            self.stack.push(Some(i));
            return Ok(Ok(()));
        }
        Ok(Err(why))
    }
    fn untake(&mut self) {
        if let Some(i) = self.stack.pop().expect("a taken step") {
            self.used[i] = false;
            if let Some(t) = self.timing.as_mut() {
                t.untake();
            }
        }
    }
    fn counts(&self, task: &Task) -> bool {
        !self.internal.contains(&task.name)
    }
    fn left(&self) -> usize {
        self.used.iter().filter(|u| !**u).count()
    }
    fn complete(&self) -> bool {
        self.used.iter().all(|u| *u)
    }
    fn fingerprint(&self) -> u64 {
        let mut h = FxHasher::default();
        self.used.hash(&mut h);
        h.write_u64(self.timing.as_ref().map_or(0, Timing::fingerprint));
        h.finish()
    }
}
