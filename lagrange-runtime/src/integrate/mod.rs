//! Integrators for first-order systems: explicit Euler, classical RK4 and adaptive Dormand-Prince 5(4).
