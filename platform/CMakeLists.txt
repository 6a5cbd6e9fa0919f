# platform/: OS-facing pieces (clocks, real-time threads, lock-free queues) will be added here.
# Intentionally empty for now so that the top-level project configures.
