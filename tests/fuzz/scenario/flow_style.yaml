{name: "x", sumo: {net: ./net.xml, routes: [routes.xml, routes.xml], step_length: 1e-1},
 ego: {route: [a, b], lane: 1, depart_pos: 0, depart_speed: 3.5, vehicle: ../advroad-missing/vehicle.yaml},
 controller: {terminal: none, lambda: .nan}, end: {time_limit_s: -1}, outputs: {fcd: no}, seed: 0x10}
