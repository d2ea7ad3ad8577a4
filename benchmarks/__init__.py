"""collsim benchmarks: ``python -m benchmarks [--quick] [--json PATH]``."""
