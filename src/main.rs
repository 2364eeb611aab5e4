//! The `cognicell` binary: everything is in the library's `cli` module.

use std::alloc::{GlobalAlloc, Layout};

use libmimalloc_sys as mi;

/// mimalloc instead of the system allocator: the kernel and the RETE make and free many
/// small objects per decision (tokens, preferences, instantiations), and the rule loader
/// frees millions of AST nodes at once; glibc's malloc was a sixth of a decision's time.
/// Called directly rather than through the `mimalloc` crate, whose wrapper takes the
/// aligned entry points for every allocation: almost all of ours need no more than the
/// word alignment every mimalloc block has, and the plain fast path is a few instructions.
struct Mimalloc;

/// What every block `mi_malloc` returns is aligned to: its size classes are whole words.
const PLAIN_ALIGN: usize = std::mem::size_of::<usize>();

// SAFETY: each method forwards to mimalloc's matching entry point, which meets the
// `GlobalAlloc` contract for the alignment it is given; the plain calls are taken only
// when the layout's alignment is at most what they guarantee.
unsafe impl GlobalAlloc for Mimalloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        unsafe {
            if layout.align() <= PLAIN_ALIGN {
                mi::mi_malloc(layout.size()) as *mut u8
            } else {
                mi::mi_malloc_aligned(layout.size(), layout.align()) as *mut u8
            }
        }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        unsafe {
            if layout.align() <= PLAIN_ALIGN {
                mi::mi_zalloc(layout.size()) as *mut u8
            } else {
                mi::mi_zalloc_aligned(layout.size(), layout.align()) as *mut u8
            }
        }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, _layout: Layout) {
        unsafe { mi::mi_free(ptr as *mut std::ffi::c_void) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        unsafe {
            if layout.align() <= PLAIN_ALIGN {
                mi::mi_realloc(ptr as *mut std::ffi::c_void, new_size) as *mut u8
            } else {
                mi::mi_realloc_aligned(ptr as *mut std::ffi::c_void, new_size, layout.align())
                    as *mut u8
            }
        }
    }
}

#[global_allocator]
static GLOBAL: Mimalloc = Mimalloc;

fn main() -> std::process::ExitCode {
    cognicell::cli::main()
}
