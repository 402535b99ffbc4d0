//! The independent checker behind `roboroute check INSTANCE PLAN`.

mod submitted;

pub use submitted::{Numbering, PlanClaims, RouteClaims, SubmittedPlan, SubmittedRoute};
