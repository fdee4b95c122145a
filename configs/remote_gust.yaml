# The Weber & Brebner swept wing (swept_wing.yaml) meeting a vertical 1-cos gust computed by
# an external solver in another process: examples/gust_peer.py, served over Zenoh on loopback.
# Start the peer first, then run:
#   python examples/gust_peer.py --listen tcp/127.0.0.1:7450 &
#   vortexhub run remote_gust
# The peer publishes the wing's velocity and position through the air (vehicle/v_N,
# vehicle/position_N: the gust as the wing sees it, docs/remote.md) and gust/w; the engine's
# state block only gives the attitude. The same model run in-process gives the same figures
# to round-off (tests/integration/test_remote_gust.py).
include: swept_wing.yaml
case: remote_gust
description: swept wing in a 1-cos vertical gust from a remote peer (Zenoh, loopback)
run: {name: remote_gust, dt: 0.0025, steps: 40}
plugins:
  gust:
    use: remote
    config:
      key: vortexhub/peers/gust
      connect: [tcp/127.0.0.1:7450]
      deadline_s: 5.0          # [s] per call; a late, dead or malformed peer fails the run
      startup_timeout_s: 30.0  # [s] waiting for the peer to announce itself
      # the spec the peer must announce: `vortexhub check` builds the bus from it without the
      # peer, and the run refuses a peer that announces another (docs/remote.md)
      spec:
        feedthrough: false
        inputs:
          - {name: aero/CL, unit: "1", optional: true}
        outputs:
          - {name: vehicle/v_N, unit: m/s, shape: [3], frame: N, start: [49.7, 0.0, 0.0]}
          - {name: vehicle/position_N, unit: m, shape: [3], frame: N}
          - {name: gust/w, unit: m/s}
  vtk: {enabled: false}
