# Contract tests: each service as a real process, driven over DDS (see harness/).
