//! Scenario files (`driveline-scenario/1`).
