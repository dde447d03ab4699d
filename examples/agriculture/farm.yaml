# SPDX-License-Identifier: Apache-2.0
# A farm for the harvest campaign of the paper's section 4.7 (Figs. 21-22):
# two fields, a farmyard with a silo, a road along the west edge of
# field_1, a combine harvester with a swivelling unloading auger and a
# tractor with a trailer on a revolute hitch. The map frame is the local
# east-north-up frame at `geodetic_origin` (x east, y north, z up, metres);
# the machines are placed by `gnss` lines (campaign.jsonl, written by
# semap-farm-gen; README.md).
semap: 1
geodetic_origin: {lat: 52.2833, lon: 8.0500, alt: 60.0}
taxonomy:
  Place: null
  Field: Place
  Farmyard: Place
  Road: Place
  Silo: Place
  Farm: null
  Vehicle: null
  Machine: Vehicle
  Harvester: Machine
  Tractor: Machine
  Trailer: Vehicle
  MachinePart: null
  Auger: MachinePart
models:
  - name: farm_boundary
    class: Farm
    links:
      - name: area
        geometry:
          - polygon: {points: [[-100, -50], [700, -50], [700, 450], [-100, 450]], height: 0.1}
  - name: field_1_plan
    class: Field
    links:
      - name: area
        geometry:
          - polygon: {points: [[0, 0], [400, 0], [400, 300], [0, 300]], height: 0.1}
  - name: field_2_plan
    class: Field
    links:
      - name: area
        geometry:
          - polygon: {points: [[420, 0], [650, 0], [650, 220], [420, 260]], height: 0.1}
  - name: farmyard_plan
    class: Farmyard
    links:
      - name: area
        geometry:
          - polygon: {points: [[-90, 330], [-12, 330], [-12, 420], [-90, 420]], height: 0.1}
  - name: road_plan
    class: Road
    links:
      - name: area
        geometry:
          - polygon: {points: [[-12, -20], [-1, -20], [-1, 400], [-12, 400]], height: 0.05}
  - name: silo
    class: Silo
    links:
      - name: bin
        geometry:
          - cylinder: {radius: 4.0, length: 15.0}
            origin: {xyz: [0, 0, 7.5]}
  - name: harvester
    class: Harvester
    urdf: urdf/harvester.urdf
  - name: tractor
    class: Tractor
    urdf: urdf/tractor.urdf
  - name: trailer
    class: Trailer
    links:
      - name: bin
        geometry:
          - box: {size: [7.0, 2.5, 2.2]}
            origin: {xyz: [-4.0, 0, 0.7]}
  - name: unloading_auger
    class: Auger
    links:
      - name: tube
        geometry:
          - box: {size: [6.5, 0.5, 0.5]}
            origin: {xyz: [3.25, 0, 0.05]}
instances:
  - {name: farm, model: farm_boundary}
  - {name: field_1, model: field_1_plan}
  - {name: field_2, model: field_2_plan}
  - {name: farmyard, model: farmyard_plan}
  - {name: road_1, model: road_plan}
  - name: silo_1
    model: silo
    pose: {xyz: [-45, 375, 0]}
  - name: harvester
    model: harvester
    pose: {xyz: [20, 5, 0], rpy: [0, 0, 1.5707963267948966]}
    joints: {auger_swivel: 1.5707963267948966}
  - name: auger
    model: unloading_auger
    parent: harvester/auger_mount
  - name: tractor
    model: tractor
    pose: {xyz: [-6.5, 40, 0], rpy: [0, 0, -1.5707963267948966]}
  - name: trailer
    model: trailer
    parent: tractor/hitch
relations:
  - name: vehicle_in_field
    test: in
    subject: {class: Vehicle, geometry: position2d}
    object: {class: Field, geometry: hull2d}
    mode: strict
  - name: vehicle_on_farm
    test: in
    subject: {class: Vehicle, geometry: position2d}
    object: {class: Farm, geometry: hull2d}
    mode: strict
  - name: vehicle_in_farmyard
    test: in
    subject: {class: Vehicle, geometry: position2d}
    object: {class: Farmyard, geometry: hull2d}
    mode: strict
  - name: vehicle_on_road
    test: in
    subject: {class: Vehicle, geometry: position2d}
    object: {class: Road, geometry: hull2d}
    mode: strict
  - name: vehicle_near_silo
    test: within_range
    subject: {class: Vehicle, geometry: hull2d}
    object: {class: Silo, geometry: hull2d}
    range: 3
  - name: trailer_near_harvester
    test: within_range
    subject: {class: Trailer, geometry: hull2d}
    object: {class: Harvester, geometry: hull2d}
    range: 4
  - name: trailer_left_of_harvester
    test: left_of
    subject: {class: Trailer, geometry: obb2d}
    object: {class: Harvester, geometry: obb2d}
    model: projection
    mode: relaxed
    scale: 1
  - name: auger_of_harvester
    test: intersects
    subject: {class: Auger, geometry: obb3d}
    object: {class: Harvester, geometry: obb3d}
  - name: auger_above_trailer
    test: above
    subject: {class: Auger, geometry: obb3d}
    object: {class: Trailer, geometry: obb3d}
    model: projection
    mode: relaxed
    scale: 1
rules:
  - 'inField(v, f) :- vehicle_in_field(v, f).'
  - 'onFarm(v, f) :- vehicle_on_farm(v, f).'
  - 'atSilo(v, s) :- vehicle_near_silo(v, s).'
  - 'isAt(v, p) :- inField(v, p).'
  - 'isAt(v, p) :- atSilo(v, p).'
  - 'isAt(v, p) :- vehicle_in_farmyard(v, p).'
  - 'isAt(v, p) :- vehicle_on_road(v, p).'
  - 'positionedForOverloading(t, h) :- Trailer(t), Harvester(h), trailer_near_harvester(t, h), trailer_left_of_harvester(t, h), auger_of_harvester(a, h), auger_above_trailer(a, t).'
