//! The `aerie` binary's allocator: mimalloc, with a small arena reservation and freed memory
//! returned at once. The library leaves the allocator to its user; `benches/candidates.rs`
//! includes this file, so that it measures the planner in the loop with the allocator that
//! `aerie mission` runs it with.
//!
//! Why mimalloc: the HTN search allocates and frees a few thousand small blocks per plan (the
//! prover's iterators, bindings, task networks); glibc's malloc and free were 17% of the
//! instructions of a planner-in-the-loop candidate (BENCHMARKS.md).
//!
//! Its options, set before the first allocation (the environment's `MIMALLOC_<NAME>` still
//! overrides them):
//! - `arena_reserve` 64 MiB: mimalloc reserves the address space of its arenas 1 GiB at a time
//!   by default. Under an address-space limit (`ulimit -v`, which the memory budget of a search
//!   reads: `aerie::memory`) that first gigabyte and the planner thread's 1 GiB stack
//!   (`htn::on_deep_stack`) would not fit in 2 GB, and the budget's measure, the process's
//!   mapped size, would grow a gigabyte at a time. 64 MiB at a time (mimalloc doubles the size
//!   every 8 arenas), the mapped size follows what the process uses.
//! - `purge_delay` 0: mimalloc keeps freed memory for a second by default before it gives it
//!   back, which made the peak resident memory of reading a 3.3 M-fact problem 10% higher than
//!   glibc's (its tables grow by reallocation); returned at once, it is as glibc's, and the
//!   search's CPU time per candidate is the same.

use std::alloc::{GlobalAlloc, Layout};
use std::ffi::{c_int, c_long, c_void};

#[global_allocator]
static ALLOCATOR: Allocator = Allocator;

/// mimalloc, through its plain `mi_malloc` where that already gives the alignment asked for.
/// The `mimalloc` crate's `MiMalloc` calls `mi_malloc_aligned` for every block, whatever its
/// alignment, whose checks (and, when the first free block is not aligned, its generic path)
/// made a quarter of the allocator's instructions in a planner-in-the-loop candidate
/// (BENCHMARKS.md, "The whole default optimisation"); the crate's blocks need no more than
/// every block of mimalloc has.
struct Allocator;

/// The alignment of every block `mi_malloc` returns: its blocks are whole machine words, on
/// pages aligned further (a block of 16 bytes or more is aligned to 16, but that is an
/// internal detail of mimalloc's; a word is the least any of its blocks has).
const MIN_ALIGN: usize = std::mem::size_of::<usize>();

// SAFETY: every block comes from mimalloc and goes back to it (`mi_free` takes any of its
// blocks, aligned or not); a plain block is returned only for an alignment it always has.
unsafe impl GlobalAlloc for Allocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if layout.align() <= MIN_ALIGN {
            // SAFETY: `GlobalAlloc::alloc`'s contract: a non-zero size.
            unsafe { mi_malloc(layout.size()) as *mut u8 }
        } else {
            // SAFETY: as above.
            unsafe { mimalloc::MiMalloc.alloc(layout) }
        }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if layout.align() <= MIN_ALIGN {
            // SAFETY: as `alloc`.
            unsafe { mi_zalloc(layout.size()) as *mut u8 }
        } else {
            // SAFETY: as `alloc`.
            unsafe { mimalloc::MiMalloc.alloc_zeroed(layout) }
        }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` is a block of this allocator.
        unsafe { mimalloc::MiMalloc.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if layout.align() <= MIN_ALIGN {
            // SAFETY: `ptr` is a block of this allocator; the new block keeps the alignment.
            unsafe { mi_realloc(ptr as *mut c_void, new_size) as *mut u8 }
        } else {
            // SAFETY: as above.
            unsafe { mimalloc::MiMalloc.realloc(ptr, layout, new_size) }
        }
    }
}

/// The options set: their number in mimalloc's `mi_option_t` (`mimalloc.h`, v3), name and value
/// (the test below checks that mimalloc reads each number by that name and has that value).
const OPTIONS: [(c_int, &str, c_long); 2] = [
    // in KiB
    (23, "arena_reserve", 64 * 1024),
    // in milliseconds
    (15, "purge_delay", 0),
];

// mimalloc's C API (built and linked by libmimalloc-sys, which declares only the allocation
// functions without its `extended` feature).
unsafe extern "C" {
    /// A block of `size` bytes (uninitialised, or zeroed), or the block `p` resized (moved if
    /// need be); aligned to a word at least.
    fn mi_malloc(size: usize) -> *mut c_void;
    fn mi_zalloc(size: usize) -> *mut c_void;
    fn mi_realloc(p: *mut c_void, size: usize) -> *mut c_void;
    /// Sets the option unless the environment (`MIMALLOC_<NAME>`) or `mi_option_set` did.
    fn mi_option_set_default(option: c_int, value: c_long);
    /// Writes mimalloc's version and every option's name and value, one line per call of `out`.
    #[cfg(test)]
    fn mi_options_print_out(
        out: unsafe extern "C" fn(msg: *const std::ffi::c_char, arg: *mut std::ffi::c_void),
        arg: *mut std::ffi::c_void,
    );
}

/// Sets the options before the first allocation: the process's constructors run before `main`
/// and before Rust's runtime allocates, and those of priority 101 (the first that is not the C
/// runtime's) before mimalloc's own (of no priority with gcc). Linux (ELF); on other systems
/// mimalloc keeps its defaults.
#[cfg(target_os = "linux")]
#[used]
#[unsafe(link_section = ".init_array.00101")]
static CONFIGURE: extern "C" fn() = configure;

#[cfg(target_os = "linux")]
extern "C" fn configure() {
    for (option, _, value) in OPTIONS {
        // SAFETY: sets one entry of mimalloc's static option table; no allocation.
        unsafe { mi_option_set_default(option, value) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::c_char;

    /// Every block has the alignment asked for, through allocation, zeroed allocation and
    /// growing and shrinking reallocation, for alignments from 1 to 4096 and sizes from 1 to
    /// 100,000 bytes (the plain and the aligned path), and keeps its contents.
    #[test]
    fn blocks_have_the_alignment_asked_for() {
        let sizes = [1, 3, 8, 12, 24, 40, 100, 1000, 4097, 100_000];
        let mut blocks = Vec::new();
        for shift in 0..13 {
            let align = 1usize << shift;
            for size in sizes {
                let layout = Layout::from_size_align(size.max(align), align).unwrap();
                // SAFETY: a non-zero size; each block freed below with its layout.
                unsafe {
                    let p = ALLOCATOR.alloc(layout);
                    let z = ALLOCATOR.alloc_zeroed(layout);
                    assert!(!p.is_null() && !z.is_null());
                    assert_eq!(p as usize % align, 0, "{layout:?}");
                    assert_eq!(z as usize % align, 0, "{layout:?}");
                    assert!((0..layout.size()).all(|i| *z.add(i) == 0));
                    p.write_bytes(0xa5, layout.size());
                    let grown = ALLOCATOR.realloc(p, layout, layout.size() * 3);
                    assert_eq!(grown as usize % align, 0, "{layout:?} grown");
                    assert!((0..layout.size()).all(|i| *grown.add(i) == 0xa5));
                    let grown_layout = Layout::from_size_align(layout.size() * 3, align).unwrap();
                    let shrunk = ALLOCATOR.realloc(grown, grown_layout, layout.size());
                    assert_eq!(shrunk as usize % align, 0, "{layout:?} shrunk");
                    assert!((0..layout.size()).all(|i| *shrunk.add(i) == 0xa5));
                    blocks.push((shrunk, layout));
                    blocks.push((z, layout));
                }
            }
        }
        for (p, layout) in blocks {
            // SAFETY: blocks of this allocator with their layouts.
            unsafe { ALLOCATOR.dealloc(p, layout) };
        }
    }

    unsafe extern "C" fn collect(msg: *const c_char, arg: *mut c_void) {
        // SAFETY: `arg` is the `String` of `options` below, `msg` a C string from mimalloc.
        let (out, msg) = unsafe { (&mut *(arg as *mut String), std::ffi::CStr::from_ptr(msg)) };
        out.push_str(&msg.to_string_lossy());
    }

    /// mimalloc's own options, as it prints them (`option 'NAME': VALUE KiB`).
    fn options() -> String {
        let mut out = String::new();
        // SAFETY: `collect` writes into `out`, which outlives the call.
        unsafe { mi_options_print_out(collect, &mut out as *mut String as *mut c_void) };
        out
    }

    /// The options the constructor set are those named (not whichever option has their
    /// number in another version of mimalloc), and the arena reservation was set before the
    /// first arena was reserved: no mapping of the process is anywhere near mimalloc's default
    /// gigabyte.
    #[test]
    #[cfg(target_os = "linux")]
    fn mimalloc_has_the_options_set() {
        let options = options();
        for (_, name, value) in OPTIONS {
            if std::env::var_os(format!("MIMALLOC_{}", name.to_uppercase())).is_some() {
                continue; // the environment's choice wins, as documented
            }
            let unit = if name == "arena_reserve" { " KiB" } else { " " };
            let want = format!("option '{name}': {value}{unit}\n");
            assert!(options.contains(&want), "{want} not in:\n{options}");
        }
        // Some allocations, so that an arena is reserved whatever ran before.
        let blocks: Vec<Vec<u8>> = (0..1000).map(|i| vec![0; 64 + i]).collect();
        let maps = std::fs::read_to_string("/proc/self/maps").unwrap();
        let largest = maps
            .lines()
            .filter_map(|l| {
                let (a, b) = l.split_whitespace().next()?.split_once('-')?;
                Some(u64::from_str_radix(b, 16).ok()? - u64::from_str_radix(a, 16).ok()?)
            })
            .max()
            .unwrap();
        drop(blocks);
        let limit = 256 * 1024 * 1024;
        assert!(largest < limit, "a mapping of {largest} bytes:\n{maps}");
    }
}
