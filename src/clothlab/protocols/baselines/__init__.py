"""The baseline strategies of the benchmark tasks (SPEC §6), as simulated counterparts."""
