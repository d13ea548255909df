# The camera's mount (app/config/extrinsics_yaml.hpp): 0.3 m ahead, 5 cm down, tilted 10 deg down.
translation_m: [0.30, 0.0, 0.05]
mount_rpy_deg: [0.0, -10.0, 0.0]
