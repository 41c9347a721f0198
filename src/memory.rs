//! The memory budget of a search, measured on the process (everything the search holds: for
//! the HTN planner the state and its undo log, the search stack, the plans kept; for the
//! assembly planner the parts' relations, the search stack, the simulations remembered), so
//! that an endless recursion or a search for 2^30 plans ends with
//! [`crate::htn::Limit::Memory`] (or the assembly planner's limit error) instead of the
//! allocator aborting the process.
//!
//! Two bounds, each checked when it applies:
//! - **resident memory**: the process may gain at most the budget over what it held at the
//!   search's first check (an HTN search's comes after 65,536 ticks, a few milliseconds; the
//!   assembly planner's at its start); by default three quarters of the memory available on the
//!   machine (the kernel's `MemAvailable`, and the cgroup's headroom when it sets
//!   `memory.max`), measured once per process, at the first check;
//! - **address space**: when the process runs under an address-space limit (`RLIMIT_AS`,
//!   `ulimit -v`, `prlimit --as`), its mapped size stays below seven eighths of it, leaving the
//!   rest for ending cleanly (printing the plans found, the message).
//!
//! Measured from `/proc/self/statm` (Linux); where that cannot be read there is no memory check.

use std::cell::{Cell, OnceCell, RefCell};
use std::fs::File;
use std::sync::OnceLock;

/// The largest memory budget a user gives, in MiB (`aerie plan --max-memory`, the scene's
/// `[planner] max_memory`): 1e9 MiB, about 950 TiB (a larger one is the same as none).
pub const MAX_MIB: u64 = 1_000_000_000;

/// The memory budget of a search ([`crate::htn::Planner::memory_limit`], the scene's
/// `[planner] max_memory`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MemoryLimit {
    /// Three quarters of the machine's available memory, and the address-space limit if set.
    #[default]
    Auto,
    /// At most this many bytes more than the process held at the search's first check (and
    /// the address-space limit if set). `Bytes(0)` stops a search at its first tick (as a node or
    /// time limit of 0), before any node.
    Bytes(u64),
    /// No memory check at all.
    Unlimited,
}

/// A bound that stopped a search, for its message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Budget {
    /// The process gained this many bytes of resident memory.
    Resident(u64),
    /// The process's mapped size reached this many bytes, seven eighths of its address-space
    /// limit.
    AddressSpace(u64),
}

impl Budget {
    /// The bound in bytes.
    pub fn bytes(self) -> u64 {
        match self {
            Budget::Resident(b) | Budget::AddressSpace(b) => b,
        }
    }
}

impl std::fmt::Display for Budget {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mb = self.bytes() as f64 / (1024.0 * 1024.0);
        match self {
            Budget::Resident(_) => write!(f, "{mb:.0} MiB of memory"),
            Budget::AddressSpace(_) => {
                write!(
                    f,
                    "{mb:.0} MiB of address space, 7/8 of the process's limit"
                )
            }
        }
    }
}

/// What the machine allows, read once per process.
struct Machine {
    page: u64,
    /// The soft `RLIMIT_AS`, if finite.
    address_space: Option<u64>,
    /// Bytes the process may still take from the machine.
    available: Option<u64>,
}

fn machine() -> &'static Machine {
    static M: OnceLock<Machine> = OnceLock::new();
    M.get_or_init(|| Machine {
        page: page_size(),
        address_space: address_space_limit(),
        available: available(),
    })
}

fn page_size() -> u64 {
    // SAFETY: sysconf has no preconditions.
    let p = unsafe { libc::sysconf(libc::_SC_PAGESIZE) };
    if p > 0 { p as u64 } else { 4096 }
}

fn address_space_limit() -> Option<u64> {
    let mut r = libc::rlimit {
        rlim_cur: 0,
        rlim_max: 0,
    };
    // SAFETY: getrlimit writes the struct it is given.
    let ok = unsafe { libc::getrlimit(libc::RLIMIT_AS, &mut r) } == 0;
    (ok && r.rlim_cur != libc::RLIM_INFINITY).then_some(r.rlim_cur)
}

/// `MemAvailable`, lowered to the cgroup's headroom when the cgroup (v2) has a limit.
fn available() -> Option<u64> {
    let meminfo = std::fs::read_to_string("/proc/meminfo").ok();
    let mem = meminfo.as_deref().and_then(|m| {
        let line = m.lines().find(|l| l.starts_with("MemAvailable:"))?;
        let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(kb * 1024)
    });
    let read = |f: &str| std::fs::read_to_string(format!("/sys/fs/cgroup/{f}")).ok();
    let cgroup = match (read("memory.max"), read("memory.current")) {
        (Some(max), Some(cur)) => match (max.trim().parse::<u64>(), cur.trim().parse::<u64>()) {
            (Ok(max), Ok(cur)) => Some(max.saturating_sub(cur)),
            _ => None,
        },
        _ => None,
    };
    match (mem, cgroup) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    }
}

/// The process's mapped size and resident memory, in bytes: the first two figures of
/// `/proc/self/statm`, read from the start of a file that each thread keeps open (the kernel
/// writes the figures anew at every read). Opening the file for every read took about 11 us
/// of CPU (its path looked up, the process's shared counts taken and given back), and every
/// search reads it when it starts: 2.5% of the CPU time of a planner-in-the-loop candidate,
/// whose search takes 400 us; a read of the open file takes under 2 us. Reopened in a
/// process forked from this one (`/proc/self` was this process).
fn usage(page: u64) -> Option<(u64, u64)> {
    use std::os::unix::fs::FileExt;
    thread_local! {
        static STATM: RefCell<Option<(u32, File)>> = const { RefCell::new(None) };
    }
    let mut buf = [0u8; 256];
    let read = STATM.with_borrow_mut(|kept| {
        let pid = std::process::id();
        if kept.as_ref().is_none_or(|(p, _)| *p != pid) {
            *kept = File::open("/proc/self/statm").ok().map(|f| (pid, f));
        }
        kept.as_ref()?.1.read_at(&mut buf, 0).ok()
    })?;
    let s = std::str::from_utf8(&buf[..read]).ok()?;
    let mut f = s.split_ascii_whitespace().map(|x| x.parse::<u64>().ok());
    Some((f.next()?? * page, f.next()?? * page))
}

/// Measures the process against the budget of one search. Nothing is read before its first
/// check: a search that ends sooner (a small problem, most of a planner-in-the-loop's
/// candidates) makes no system call for its budget.
pub(crate) struct Meter {
    limit: MemoryLimit,
    /// Fixed at the first check, its resident memory the base; `None` inside when nothing is
    /// to be checked or the process cannot be measured.
    bounds: OnceCell<Option<Bounds>>,
    peak: Cell<u64>,
    hit: Cell<Option<Budget>>,
}

/// What a meter measures against.
struct Bounds {
    page: u64,
    base: u64,
    resident: Option<u64>,
    address_space: Option<u64>,
}

/// The resident budget and the mapped-size bound of `limit` on machine `m`.
fn bounds_of(limit: MemoryLimit, m: &Machine) -> (Option<u64>, Option<u64>) {
    let resident = match limit {
        MemoryLimit::Auto => m.available.map(|a| a / 4 * 3),
        MemoryLimit::Bytes(b) => Some(b),
        MemoryLimit::Unlimited => None,
    };
    (resident, m.address_space.map(|a| a / 8 * 7))
}

impl Meter {
    /// The meter of a search starting now; `None` for no budget.
    pub(crate) fn start(limit: MemoryLimit) -> Option<Meter> {
        (limit != MemoryLimit::Unlimited).then(|| Meter {
            limit,
            bounds: OnceCell::new(),
            peak: Cell::new(0),
            hit: Cell::new(None),
        })
    }

    /// The bounds (fixed at the first call) and the process's mapped size and resident
    /// memory now.
    fn measure(&self) -> Option<(&Bounds, (u64, u64))> {
        if let Some(bounds) = self.bounds.get() {
            let b = bounds.as_ref()?;
            return Some((b, usage(b.page)?));
        }
        let m = machine();
        let now = usage(m.page);
        let first = now.and_then(|(_, base)| match bounds_of(self.limit, m) {
            (None, None) => None,
            (resident, address_space) => Some(Bounds {
                page: m.page,
                base,
                resident,
                address_space,
            }),
        });
        let b = self.bounds.get_or_init(|| first).as_ref()?;
        Some((b, now?))
    }

    /// Whether the process is over a bound now.
    pub(crate) fn exceeded(&self) -> bool {
        let Some((b, (mapped, resident))) = self.measure() else {
            return false;
        };
        let gained = resident.saturating_sub(b.base);
        self.peak.set(self.peak.get().max(gained));
        let hit = if b.address_space.is_some_and(|a| mapped >= a) {
            b.address_space.map(Budget::AddressSpace)
        } else if b.resident.is_some_and(|r| gained >= r) {
            b.resident.map(Budget::Resident)
        } else {
            None
        };
        self.hit.set(hit);
        hit.is_some()
    }

    /// The bound that stopped the search, else the resident budget (or the address space).
    pub(crate) fn budget(&self) -> Budget {
        self.hit
            .get()
            .unwrap_or_else(|| match bounds_of(self.limit, machine()) {
                (Some(r), _) => Budget::Resident(r),
                (None, a) => Budget::AddressSpace(a.unwrap_or(0)),
            })
    }

    /// The most resident memory gained at any check, in bytes.
    pub(crate) fn peak(&self) -> u64 {
        self.peak.get()
    }
}
