//! Generated code allocates nothing on the heap: a counting global allocator sees no allocation during thousands of
//! evaluations of every generated function.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use common::systems::DoublePendulumRelative;
use lagrange::nalgebra::Vector2;
use lagrange::prelude::*;

/// Counts the allocations of the threads that ask for it ([`COUNTED`]), on top of the system allocator.
struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Whether this thread's allocations are counted: the test's own thread only, so that the harness's threads,
    /// which may allocate while the test runs, do not count. A constant `Cell` needs no allocation or destructor.
    static COUNTED: Cell<bool> = const { Cell::new(false) };
}

// SAFETY: every call is forwarded unchanged to the system allocator; only a counter is added.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTED.try_with(Cell::get).unwrap_or(false) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        // SAFETY: the caller's contract for `alloc` is passed on as is.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract for `dealloc` is passed on as is.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn generated_functions_do_not_allocate() {
    let system = DoublePendulumRelative { b: 0.1, ..DoublePendulumRelative::new() };
    let mut sink = 0.0;
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTED.with(|counted| counted.set(true));
    for i in 0..1000 {
        let x = f64::from(i) * 1e-3;
        let (q, qd, tau) = (Vector2::new(x, 1.0 - x), Vector2::new(0.5, -x), Vector2::new(x, x));
        sink += system.mass_matrix(&q).sum()
            + system.coriolis_matrix(&q, &qd).sum()
            + system.coriolis_vector(&q, &qd).sum();
        sink += system.gravity(&q).sum() + system.kinetic_energy(&q, &qd) + system.potential_energy(&q);
        sink += system.dissipation_function(&q, &qd) + system.dissipation_force(&q, &qd).sum();
        sink += system.energy_function(&q, &qd) + system.mass_matrix_and_bias(&q, &qd).1.sum();
        let qdd = system.forward_dynamics(&q, &qd, &tau).unwrap();
        sink += system.inverse_dynamics(&q, &qd, &qdd).sum();
        sink += system.rhs(0.0, &DoublePendulumRelative::state(q, qd), &tau).unwrap().sum();
    }
    COUNTED.with(|counted| counted.set(false));
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert!(sink.is_finite());
    assert_eq!(after - before, 0, "generated code allocated {} times", after - before);
}
