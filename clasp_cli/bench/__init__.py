"""The benchmark: trials over tasks, a crash-safe result store, Table II-style reports and plots."""
