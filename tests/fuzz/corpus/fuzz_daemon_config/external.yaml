rate_hz: 500
spin_margin_us: 0
robot_model: panda.yaml
tool: flange
backend: external
limits: {position_margin_rad: 0.01, velocity_fraction: 0.5, use_acceleration_limits: false, acceleration_fraction: 1}
motion: {move_acceleration_rad_s2: 2, completion_tolerance_rad: 0.01, settle_timeout_s: 1, ik_max_iterations: 10, point_max_iterations: 10, max_requests_per_tick: 1}
watchdog: {max_consecutive_overruns: 3, stale_state_timeout_s: 0.1, tracking_error_limit_rad: 0.1}
status_rate_hz: 10
dds: {domain_id: 7, topic_prefix: x}
