# Examples: single-file programs, each also run as a test.
