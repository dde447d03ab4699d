# SPDX-License-Identifier: Apache-2.0
# A Franka Panda on a desk (paper Fig. 20): per-link relations of the arm
# with the desk, a mug and a shelf, kept current as the joints move.
# franka_panda/ is Franka Emika's description as pybullet ships it
# (Apache-2.0, franka_panda/LICENSE.txt; collision meshes only). The arm's
# base stands on the desk top facing +x; reach.jsonl (generate_reach.py)
# moves it over the mug and into the shelf and back. README.md.
semap: 1
taxonomy:
  Object: null
  Furniture: Object
  Table: Furniture
  Shelf: Furniture
  Mug: Object
  Robot: null
  Arm: Robot
models:
  - name: desk
    class: Table
    links:
      - name: body
        geometry:
          - box: {size: [1.6, 1.2, 0.04]}
            origin: {xyz: [0.8, 0.6, 0.73]}
          - box: {size: [0.05, 0.05, 0.71]}
            origin: {xyz: [0.05, 0.05, 0.355]}
          - box: {size: [0.05, 0.05, 0.71]}
            origin: {xyz: [1.55, 0.05, 0.355]}
          - box: {size: [0.05, 0.05, 0.71]}
            origin: {xyz: [0.05, 1.15, 0.355]}
          - box: {size: [0.05, 0.05, 0.71]}
            origin: {xyz: [1.55, 1.15, 0.355]}
  - name: shelf
    class: Shelf
    links:
      - name: sides
        geometry:
          - box: {size: [0.02, 0.3, 1.6]}
            origin: {xyz: [0.01, 0.15, 0.8]}
          - box: {size: [0.02, 0.3, 1.6]}
            origin: {xyz: [0.79, 0.15, 0.8]}
      - name: board_1
        geometry:
          - box: {size: [0.76, 0.3, 0.02]}
      - name: board_2
        geometry:
          - box: {size: [0.76, 0.3, 0.02]}
      - name: board_3
        geometry:
          - box: {size: [0.76, 0.3, 0.02]}
    joints:
      - {name: board_1_fixed, type: fixed, parent: sides, child: board_1, origin: {xyz: [0.4, 0.15, 0.4]}}
      - {name: board_2_fixed, type: fixed, parent: sides, child: board_2, origin: {xyz: [0.4, 0.15, 0.8]}}
      - {name: board_3_fixed, type: fixed, parent: sides, child: board_3, origin: {xyz: [0.4, 0.15, 1.2]}}
  - name: mug
    class: Mug
    links:
      - name: body
        geometry:
          - cylinder: {radius: 0.04, length: 0.1}
            origin: {xyz: [0, 0, 0.05]}
  - name: panda
    class: Arm
    urdf: franka_panda/panda.urdf
instances:
  - {name: desk, model: desk}
  - name: shelf
    model: shelf
    pose: {xyz: [-0.1, 1.22, 0]}
  - name: mug
    model: mug
    pose: {xyz: [0.905, 0.6, 0.75]}
  - name: panda
    model: panda
    pose: {xyz: [0.3, 0.6, 0.75]}
    joints: {panda_joint1: 0.0, panda_joint2: -0.785, panda_joint3: 0.0, panda_joint4: -2.356, panda_joint5: 0.0, panda_joint6: 1.571, panda_joint7: 0.785}
relations:
  - name: link_above_desk
    test: above
    subject: {names: [panda], geometry: obb3d}
    object: {names: [desk], geometry: obb3d}
    model: projection
    mode: strict
    scale: 2
    per_link: true
  - name: link_near_mug
    test: within_range
    subject: {names: [panda], geometry: hull3d}
    object: {names: [mug], geometry: hull3d}
    range: 0.1
    per_link: true
  - name: link_intersects_shelf
    test: intersects
    subject: {names: [panda], geometry: obb3d}
    object: {names: [shelf], geometry: obb3d}
    per_link: true
