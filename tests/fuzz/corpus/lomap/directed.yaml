directed: true
graph:
  nodes: {a0: {}, a1: {prop: !!set {x: null}}, a02: {coordinate: [2.5, 3]}}
  edges: [[a0, a1, {weight: 1}], [a1, a02, {weight: 3}], [a02, a0]]
