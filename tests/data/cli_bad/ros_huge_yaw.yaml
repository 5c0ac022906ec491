# A ROS map whose origin yaw is far past any angle (it once hung the yaw normalisation).
image: ros_yaw.pgm
resolution: 0.05
origin: [-10, -10, 1e300]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
