"""What runs in the supervisor process: the gymnasium SupervisorEnv hierarchy and tasks."""
