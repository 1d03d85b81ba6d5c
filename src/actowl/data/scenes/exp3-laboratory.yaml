# Experiment 3 of the paper: a real university laboratory (HSR robot, Ritsumeikan University).
#
# What the paper states (Section "Experiment 3"):
#   - 7 users and 48 objects, each with a known ownership label; positions and class labels
#     known from prior exploration (gmapping map, Detic detections);
#   - each student has a desk in one room and there is a shared space for meetings
#     (the laboratory prompt); the position-distribution figure shows the shared objects'
#     distribution on the left;
#   - objects of different users often look alike, so attributes are weak cues: the attribute
#     modality is down-weighted, omega_attribute = 0.1, omega_answer = 5.0, omega_position = 1;
#   - 18 classes (Table 3), so the attribute vector is 18 + 6 + 3 + 3 = 30-D;
#     the LLM called Clock, Dining Table, Printer, Potted Plant, Refrigerator, Trash bin Can
#     shared and Backpack, Bed, Book, Bottle, Chair, Cup, Desk, Handbag/Satchel, Laptop,
#     Monitor/TV, Mouse, Pillow owned;
#   - L = 8 concepts, K = 8 position distributions, i_n fixed to the true area.
# The real coordinates were not published, so the layout had to be invented:
#   - one 12 m x 8 m room (x east 0..12, y north 0..8, metres); the meeting space fills the
#     west 4 m (area meeting_space), seven desks stand against the north wall (desk_1..4) and
#     the south wall (desk_5..7) with a corridor between; 7 desk areas + 1 meeting area = 8
#     areas = K;
#   - students sato, suzuki, takahashi, tanaka, ito, watanabe, yamamoto own desk_1..desk_7;
#   - every student has a desk (white), a chair (black) and a laptop (black); cups are white,
#     monitors and mice black, so appearance barely tells owners apart, as the paper reports;
#   - the six Table-3 shared classes (8 objects) all stand in the meeting space and are all
#     truly shared; every other class is owned (40 objects);
#   - three owned objects were left in the meeting space (sato's cup and tanaka's book on the
#     meeting table, ito's bottle beside it), as happens in real labs; their `area` is the
#     meeting space, because the paper fixes i_n to where the object is observed;
#   - ito keeps a folding cot (Bed) and a pillow at the desk;
#   - the meeting table is both a furniture landmark and the Dining Table object; likewise
#     each desk is a landmark and a Desk object;
#   - sizes and shapes by class, the table of actowl.generate.
name: exp3-laboratory
environment: laboratory
owners: [sato, suzuki, takahashi, tanaka, ito, watanabe, yamamoto]
areas:
  - {name: meeting_space, box: [0.2, 0.2, 3.8, 7.8]}
  - {name: desk_1, box: [4.2, 5.4, 6.1, 7.8]}
  - {name: desk_2, box: [6.1, 5.4, 8.0, 7.8]}
  - {name: desk_3, box: [8.0, 5.4, 9.9, 7.8]}
  - {name: desk_4, box: [9.9, 5.4, 11.8, 7.8]}
  - {name: desk_5, box: [4.2, 0.2, 6.7, 2.6]}
  - {name: desk_6, box: [6.7, 0.2, 9.2, 2.6]}
  - {name: desk_7, box: [9.2, 0.2, 11.8, 2.6]}
furniture:
  - {name: meeting table, category: Dining Table, x: 2.0, y: 4.0, area: meeting_space}
  - {name: whiteboard, category: Whiteboard, x: 0.2, y: 3.0, area: meeting_space}
  - {name: printer stand, category: Cabinet, x: 0.6, y: 7.3, area: meeting_space}
  - {name: kitchenette counter, category: Counter, x: 0.5, y: 1.5, area: meeting_space}
  - {name: desk 1, category: Desk, x: 5.15, y: 7.3, area: desk_1}
  - {name: desk 2, category: Desk, x: 7.05, y: 7.3, area: desk_2}
  - {name: desk 3, category: Desk, x: 8.95, y: 7.3, area: desk_3}
  - {name: desk 4, category: Desk, x: 10.85, y: 7.3, area: desk_4}
  - {name: desk 5, category: Desk, x: 5.45, y: 0.7, area: desk_5}
  - {name: desk 6, category: Desk, x: 7.95, y: 0.7, area: desk_6}
  - {name: desk 7, category: Desk, x: 10.5, y: 0.7, area: desk_7}
model:
  concepts: 8
  position_components: 8
  weights: {position: 1.0, attribute: 0.1, answer: 5.0}
objects:
  # sato, desk_1 (north wall, west)
  - {id: desk-1, class: Desk, x: 5.15, y: 7.3, color: white, size: large, shape: square, area: desk_1, owner: sato}
  - {id: chair-1, class: Chair, x: 5.15, y: 6.6, color: black, size: large, shape: square, area: desk_1, owner: sato}
  - {id: laptop-1, class: Laptop, x: 4.85, y: 7.25, color: black, size: medium, shape: square, area: desk_1, owner: sato}
  - {id: monitor-tv-1, class: Monitor/TV, x: 5.45, y: 7.5, color: black, size: medium, shape: square, area: desk_1, owner: sato}
  - {id: bottle-1, class: Bottle, x: 5.7, y: 7.2, color: blue, size: medium, shape: round, area: desk_1, owner: sato}
  # suzuki, desk_2
  - {id: desk-2, class: Desk, x: 7.05, y: 7.3, color: white, size: large, shape: square, area: desk_2, owner: suzuki}
  - {id: chair-2, class: Chair, x: 7.05, y: 6.6, color: black, size: large, shape: square, area: desk_2, owner: suzuki}
  - {id: laptop-2, class: Laptop, x: 6.8, y: 7.25, color: black, size: medium, shape: square, area: desk_2, owner: suzuki}
  - {id: mouse-1, class: Mouse, x: 7.35, y: 7.2, color: black, size: small, shape: round, area: desk_2, owner: suzuki}
  - {id: backpack-1, class: Backpack, x: 7.7, y: 6.5, color: black, size: large, shape: square, area: desk_2, owner: suzuki}
  # takahashi, desk_3
  - {id: desk-3, class: Desk, x: 8.95, y: 7.3, color: white, size: large, shape: square, area: desk_3, owner: takahashi}
  - {id: chair-3, class: Chair, x: 8.95, y: 6.6, color: black, size: large, shape: square, area: desk_3, owner: takahashi}
  - {id: laptop-3, class: Laptop, x: 8.7, y: 7.25, color: black, size: medium, shape: square, area: desk_3, owner: takahashi}
  - {id: monitor-tv-2, class: Monitor/TV, x: 9.2, y: 7.5, color: black, size: medium, shape: square, area: desk_3, owner: takahashi}
  - {id: mouse-2, class: Mouse, x: 9.35, y: 7.15, color: black, size: small, shape: round, area: desk_3, owner: takahashi}
  - {id: book-1, class: Book, x: 9.5, y: 7.3, color: green, size: medium, shape: square, area: desk_3, owner: takahashi}
  # tanaka, desk_4 (north wall, east)
  - {id: desk-4, class: Desk, x: 10.85, y: 7.3, color: white, size: large, shape: square, area: desk_4, owner: tanaka}
  - {id: chair-4, class: Chair, x: 10.85, y: 6.6, color: black, size: large, shape: square, area: desk_4, owner: tanaka}
  - {id: laptop-4, class: Laptop, x: 10.6, y: 7.25, color: black, size: medium, shape: square, area: desk_4, owner: tanaka}
  - {id: cup-1, class: Cup, x: 11.2, y: 7.2, color: white, size: small, shape: round, area: desk_4, owner: tanaka}
  # ito, desk_5 (south wall, west), with a folding cot and a pillow
  - {id: desk-5, class: Desk, x: 5.45, y: 0.7, color: white, size: large, shape: square, area: desk_5, owner: ito}
  - {id: chair-5, class: Chair, x: 5.45, y: 1.4, color: black, size: large, shape: square, area: desk_5, owner: ito}
  - {id: laptop-5, class: Laptop, x: 5.2, y: 0.75, color: black, size: medium, shape: square, area: desk_5, owner: ito}
  - {id: cup-2, class: Cup, x: 5.8, y: 0.8, color: white, size: small, shape: round, area: desk_5, owner: ito}
  - {id: bed-1, class: Bed, x: 6.35, y: 1.5, color: blue, size: large, shape: square, area: desk_5, owner: ito}
  - {id: pillow-1, class: Pillow, x: 6.35, y: 2.2, color: white, size: medium, shape: square, area: desk_5, owner: ito}
  # watanabe, desk_6
  - {id: desk-6, class: Desk, x: 7.95, y: 0.7, color: white, size: large, shape: square, area: desk_6, owner: watanabe}
  - {id: chair-6, class: Chair, x: 7.95, y: 1.4, color: black, size: large, shape: square, area: desk_6, owner: watanabe}
  - {id: laptop-6, class: Laptop, x: 7.7, y: 0.75, color: black, size: medium, shape: square, area: desk_6, owner: watanabe}
  - {id: monitor-tv-3, class: Monitor/TV, x: 8.2, y: 0.55, color: black, size: medium, shape: square, area: desk_6, owner: watanabe}
  - {id: backpack-2, class: Backpack, x: 8.6, y: 1.5, color: black, size: large, shape: square, area: desk_6, owner: watanabe}
  # yamamoto, desk_7 (south wall, east)
  - {id: desk-7, class: Desk, x: 10.5, y: 0.7, color: white, size: large, shape: square, area: desk_7, owner: yamamoto}
  - {id: chair-7, class: Chair, x: 10.5, y: 1.4, color: black, size: large, shape: square, area: desk_7, owner: yamamoto}
  - {id: laptop-7, class: Laptop, x: 10.25, y: 0.75, color: black, size: medium, shape: square, area: desk_7, owner: yamamoto}
  - {id: mouse-3, class: Mouse, x: 10.8, y: 0.7, color: black, size: small, shape: round, area: desk_7, owner: yamamoto}
  - {id: cup-3, class: Cup, x: 10.95, y: 0.85, color: white, size: small, shape: round, area: desk_7, owner: yamamoto}
  - {id: handbag-satchel-1, class: Handbag/Satchel, x: 11.3, y: 1.5, color: black, size: medium, shape: triangle, area: desk_7, owner: yamamoto}
  # owned things left in the meeting space
  - {id: cup-4, class: Cup, x: 2.3, y: 4.3, color: white, size: small, shape: round, area: meeting_space, owner: sato}
  - {id: book-2, class: Book, x: 1.7, y: 3.8, color: blue, size: medium, shape: square, area: meeting_space, owner: tanaka}
  - {id: bottle-2, class: Bottle, x: 2.0, y: 3.7, color: green, size: medium, shape: round, area: meeting_space, owner: ito}
  # shared, all in the meeting space (the paper's Table 3 classes)
  - {id: dining-table-1, class: Dining Table, x: 2.0, y: 4.0, color: white, size: large, shape: square, area: meeting_space, owner: shared}
  - {id: clock-1, class: Clock, x: 0.25, y: 5.5, color: white, size: medium, shape: round, area: meeting_space, owner: shared}
  - {id: printer-1, class: Printer, x: 0.6, y: 7.3, color: white, size: large, shape: square, area: meeting_space, owner: shared}
  - {id: refrigerator-1, class: Refrigerator, x: 0.5, y: 0.6, color: white, size: large, shape: square, area: meeting_space, owner: shared}
  - {id: potted-plant-1, class: Potted Plant, x: 3.5, y: 7.5, color: green, size: large, shape: round, area: meeting_space, owner: shared}
  - {id: potted-plant-2, class: Potted Plant, x: 3.5, y: 0.5, color: green, size: large, shape: round, area: meeting_space, owner: shared}
  - {id: trash-bin-can-1, class: Trash bin Can, x: 1.3, y: 0.4, color: black, size: medium, shape: round, area: meeting_space, owner: shared}
  - {id: trash-bin-can-2, class: Trash bin Can, x: 0.5, y: 6.5, color: black, size: medium, shape: round, area: meeting_space, owner: shared}
