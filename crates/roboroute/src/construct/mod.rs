//! Construction methods: the seed paper's sweep + Ballou insertion savings, the classical
//! baselines (Gillett-Miller sweep, Clarke-Wright savings), and nested crossing-free routes for
//! many robots (`nested`).

mod ballou;
mod fenced_tour;
mod nested;
mod paper;
mod savings;
mod sweep;
mod sweep_rays;
mod tour;

pub use ballou::{ballou, ballou_reference};
pub use nested::{NESTED_BANDS, nested, nested_cheapest, nested_cheapest_until};
pub use paper::{paper, polar_order};
pub use savings::savings;
pub use sweep::{sweep, sweep_until};
pub use tour::improve_tour;

#[cfg(test)]
mod limit_tests;
