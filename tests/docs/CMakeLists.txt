# Documentation checks: being written.
