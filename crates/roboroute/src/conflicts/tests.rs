//! Tests of the conflict phase on small grid maps.
