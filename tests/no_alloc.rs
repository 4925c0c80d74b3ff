//! The right-hand side and the integrator's inner loop allocate nothing (physics.md §10):
//! counted with a global allocator wrapper in this test binary.

#![allow(unsafe_code)] // a counting global allocator is unsafe by nature

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

const N: usize = steerage::model::dynamics::N_STATE;

#[test]
fn rhs_and_stepper_do_not_allocate() {
    let s = steerage::ship::load("kvlcc2-l7", None, &[]).unwrap();
    let (model, _) = steerage::model::build::build(&s.file).unwrap();
    let c = steerage::model::Controls { delta_rate: 0.2, ..Default::default() };
    let mut y = model.straight(1.1725, 11.786);
    y[steerage::model::dynamics::IDELTA] = 0.3;
    let mut stepper = steerage::integrate::Dopri5::<N>::new(1e-7, [1e-7; N], 5.0, 0.05);
    let mut t = 0.0;
    let before = ALLOCS.load(Ordering::SeqCst);
    let mut dy = [0.0; N];
    for _ in 0..1000 {
        model.rhs(&y, &c, &mut dy);
    }
    let out = stepper.advance(
        &mut |_t, s: &[f64; N], d: &mut [f64; N]| model.rhs(s, &c, d),
        &mut t,
        &mut y,
        1.5,
        &|_t, s: &[f64; N]| [s[steerage::model::dynamics::IPSI] - 0.005, s[steerage::model::dynamics::IR]],
        &mut |_, _, _| Ok::<(), ()>(()),
    );
    let after = ALLOCS.load(Ordering::SeqCst);
    assert!(out.is_ok());
    assert_eq!(after - before, 0, "allocations in the RHS / stepper");
    assert!(stepper.evals > 10);
}
