//! A bare-metal program that links the dynamics of the library: the linker must resolve every function they call
//! (the trigonometry, the float arithmetic), with nothing from std or a C library.
#![no_std]
#![no_main]

use core::panic::PanicInfo;

use lagrange::nalgebra::SVector;

/// The entry point: evaluates every function of the library at one state, so that the linker keeps them all.
// The symbol the linker starts from must keep its name; naming a symbol is an unsafe attribute.
#[allow(unsafe_code)]
#[unsafe(no_mangle)]
pub extern "C" fn _start() -> ! {
    let q = SVector::<f64, 7>::from([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]);
    let tau = lagrange_no_std::panda_gravity_compensation(&q);
    let qdd = lagrange_no_std::panda_forward_dynamics(&q, &SVector::zeros(), &tau);
    let m = lagrange_no_std::panda_mass_matrix(&q);
    let m2 = lagrange_no_std::pendulum_mass_matrix(&SVector::<f32, 2>::new(0.3, -0.2));
    let x = lagrange_no_std::pendulum_euler_step(&SVector::<f64, 4>::new(0.3, -0.2, 0.0, 0.0), 1e-3);
    let a = lagrange_no_std::pendulum_accelerations(&SVector::zeros(), &SVector::zeros(), &SVector::zeros());
    let constrained =
        lagrange_no_std::cartesian_pendulum_accelerations(&SVector::<f64, 2>::new(0.6, -0.8), &SVector::zeros());
    let valid = lagrange_no_std::racket_validate(1.0, 3.0, 2.0);
    let chain = lagrange_no_std::chain_gravity(&SVector::<f64, 3>::new(0.4, -0.9, 2.1));
    let mut base = SVector::<f64, 19>::zeros();
    base[6] = 1.0;
    let solo = lagrange_no_std::solo_mass_matrix(&base);
    let lin = lagrange_no_std::cart_pole_linearization(&SVector::zeros(), 0.5);
    core::hint::black_box((qdd, m, m2, x, a, constrained.ok(), valid.is_ok(), chain, solo, lin.ok()));
    loop {}
}

/// A panic stops the controller where it is.
#[panic_handler]
fn panic(_: &PanicInfo<'_>) -> ! {
    loop {}
}
