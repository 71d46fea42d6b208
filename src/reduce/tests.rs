//! Tests of the reduction, against an independent evaluation.
