# Hostile and broken peers (issue 12): bounded attack loops against the built tree, on
# loopback only. Each part floods, stalls or forges input against one real process and
# asserts what the issue demands: resident memory under a stated bound, SIGINT/SIGTERM still
# stop it within 1 s, no permanent actuator stop from one forged packet.
# One folder per target: ur/ (UR bridge), can/ (CAN bridge), tools/ (harc launch, harc bag).
add_subdirectory(ur)
add_subdirectory(can)
add_subdirectory(tools)
