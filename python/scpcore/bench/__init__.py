"""The benchmark `scp-bench bench` runs (throughput: SC-experiments per second against its peers, pybullet and
MuJoCo, set up as their users would, in peers), and the base-creep protocol (creep) that the tests and the solver
accuracy study measure sanity with. The peers need `.[bench]`."""
