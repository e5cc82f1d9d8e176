# canyon-server configuration. Every key is optional; the values below are the built-in defaults.
# Command-line flags override this file (canyon-server --help); `canyon-server --print-config`
# shows what is in force. docs/server.md explains the behaviour behind each key.
#   canyon-server --config config/server.yaml

domain: 0                   # DDS domain id, 0..232 (DDS itself: CYCLONEDDS_URI, else the bundled loopback-only config)
partition: ""               # DDS partition served ("" = the default partition); splits a fleet over servers
server_id: ""               # name in the Status samples; "" = canyon-server-<host>-<pid>

# Estimators each vehicle gets at its first sample (ekf-lc, ekf-tc, fgo-lc, fgo-tc); control
# requests can enable or disable any of the four later.
estimators: [ekf-lc, ekf-tc, fgo-lc, fgo-tc]

# Estimator options (noise, window, retention, smoother backend): a file in the format of
# config/canyon.yaml, relative to this file. "" = the built-in defaults (the paper's).
# Single keys can be overridden on the command line: --set gnss.s_uere=5, --window 30, --retention 600.
estimator_config: ""

max_vehicles: 16            # vehicles served at once; samples of further vehicles get a diagnostic
status_period_s: 1          # a Status sample per vehicle this often
latency_samples: 1000       # recent updates per estimator behind the latency p50/p99 in Status
shutdown_timeout_s: 5       # at SIGINT/SIGTERM: bound on draining input and waiting for acknowledgements
idle_wait_s: 0.05           # longest wait for input before housekeeping (holds, status) runs again

# How each vehicle's IMU and GNSS streams are put in processing order (all IMU at or before t,
# then the epoch at t: the offline runner's order).
alignment:
  imu_hold_s: 0.5           # wall-clock wait of a GNSS epoch for the IMU to pass it; also how long a
                            # vehicle must send GNSS without IMU to count as having none
  reorder_window_s: 0.02    # IMU data held back (s of data time) to sort samples arriving out of order;
                            # an epoch at t waits for IMU newer than t + this (latency at real-time rates)
  max_pending_epochs: 1000  # GNSS epochs waiting per vehicle; beyond, the oldest goes without waiting
  max_buffered_imu: 100000  # IMU samples held per vehicle; beyond, the oldest go to the estimators
  max_lead_s: 60            # a sample this far (s of data time) after the vehicle's newest is refused as
                            # from the future (it would make every later real sample look late)
  lead_confirmations: 20    # so many such in a row, nothing near the stream between: its new time
journal:                    # what a restarted server rebuilds its vehicles from (docs/reliability.md)
  path: ""                  # SQLite file (relative: to this file's directory); "" = no journal
  sync: normal              # normal: survives a killed server; full: an fsync per commit, survives a power cut
  retention_s: 86400        # data time kept per vehicle behind its newest epoch (control orders are kept)
  compact_batch: 2000       # expired rows deleted per commit at most, so compaction never pauses estimation
