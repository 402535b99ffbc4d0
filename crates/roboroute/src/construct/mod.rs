//! Construction methods: the seed paper's sweep + Ballou insertion savings, and the classical
//! baselines (Gillett-Miller sweep, Clarke-Wright savings).

mod ballou;
mod paper;
mod savings;
mod sweep;
mod tour;

pub use ballou::{ballou, ballou_reference};
pub use paper::paper;
pub use savings::savings;
pub use sweep::sweep;
pub use tour::improve_tour;

#[cfg(test)]
mod limit_tests;
