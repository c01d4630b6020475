name: small
directed: false
graph:
  nodes:
    q1: {prop: !!set {red: null}, coordinate: (0, 0)}
    q2: {prop: [blue, red], coordinate: "1, 0", shape: [[0, 0], [1, 0], [1, 1]]}
    q3: null
  edges:
  - [q1, q2, {weight: 2}]
  - [q2, q3]
  - [q1, q1, {weight: 1}]
  - [q3, q3, null]
