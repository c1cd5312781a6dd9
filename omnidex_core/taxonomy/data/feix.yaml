# OmniDex grasp-taxonomy knowledge base: the 33 grasp types of the GRASP taxonomy (Feix et al. 2016).
#
# The classification axes (coarse class, opposition, virtual fingers, thumb position) follow Feix et al.; the
# disputed reference rows are settled in `decision` entries (reasons in docs/taxonomy.md). Everything else per
# type -- contact links and regions, palm contact, object size ranges, pose hints, discrimination rules and
# examples -- is OmniDex's own modelling for grasp generation and reasoning, written for this project.
# Vocabulary: fingers thumb/index/middle/ring/little; link roles proximal/middle/distal/tip; region kinds
# pad/tip/side; palm. Schema: omnidex_core/taxonomy/models.py.
schema: 1
taxonomy: "GRASP taxonomy of human grasp types (Feix, Romero, Schmiedmayer, Dollar, Kragic, IEEE THMS 46(1):66-77, 2016)"
provenance:
  - "Axes and the 33 types: Feix et al. 2016; numbering and names as in reference/feix_taxonomy.json (the Dexonomy numbering)."
  - "Contacts, sizes, pose hints, discrimination rules and examples: OmniDex modelling choices (see docs/taxonomy.md)."

hands:
  leap:
    fingers: [thumb, index, middle, ring]
    opposable_thumb: true
    infeasible:
      6: >-
        Prismatic 4 Finger is defined by four fingers (index..little) in a row opposite the thumb; with no little
        finger its VF2 collapses to index-ring, which is exactly Prismatic 3 Finger (7) - the two differ only in
        digit count, so a LEAP grasp of this type cannot be told apart from type 7.
  dlr_hit2:
    fingers: [thumb, index, middle, ring, little]
    opposable_thumb: true
    infeasible: {}

types:
  # ---------------------------------------------------------------- power, palm opposition, thumb abducted
  - id: 1
    name: Large Diameter
    aliases: [large wrap, cylindrical grasp large]
    coarse: power
    opposition: palm
    thumb: abducted
    vf1: [palm]
    vf2: [index, middle, ring, little]
    palm_contact: true
    contacts:
      thumb: {links: [proximal, distal], regions: [pad]}
      index: {links: [proximal, middle, distal], regions: [pad]}
      middle: {links: [proximal, middle, distal], regions: [pad]}
      ring: {links: [proximal, middle, distal], regions: [pad]}
      little: {links: [proximal, middle, distal], regions: [pad]}
    object_size_mm: {dimension: diameter, min: 45, max: 110}
    pose: {pregrasp: power_pregrasp, flexion: medium, thumb_placement: wrap}
    force: "fingers press the object into the palm (along the palm normal); the abducted thumb closes the wrap from the other side"
    description: "Whole-hand wrap of a thick cylinder: the palm and all four fingers enclose it, fingers only moderately curled because the object is wide, thumb wrapped round the opposite side."
    look_alikes:
      - {id: 2, by: [object_size, flexion], rule: "Large Diameter: object wider than about 45 mm, fingers moderately curled and fingertips far from the thumb. Small Diameter: thin object, fingers fully curled, tips reach the palm or overlap the thumb."}
      - {id: 3, by: [object_size, flexion], rule: "Medium Wrap sits between them: medium cylinder, fingers strongly curled, fingertips close to but not past the thumb."}
      - {id: 11, by: [object_shape], rule: "Power Sphere wraps a ball: fingers spread apart and curved in two directions; Large Diameter wraps a cylinder with fingers side by side along its axis."}
      - {id: 10, by: [object_shape, contact_location], rule: "Power Disk holds a flat disc by its rim with the palm on the face; Large Diameter encloses a long cylinder along its side."}
    examples: ["holding a wine bottle by its body", "lifting a large jar", "gripping a thick pipe or tube"]

  - id: 2
    name: Small Diameter
    aliases: [small wrap, power grip small]
    coarse: power
    opposition: palm
    thumb: abducted
    vf1: [palm]
    vf2: [index, middle, ring, little]
    palm_contact: true
    contacts:
      thumb: {links: [proximal, distal], regions: [pad]}
      index: {links: [proximal, middle, distal], regions: [pad]}
      middle: {links: [proximal, middle, distal], regions: [pad]}
      ring: {links: [proximal, middle, distal], regions: [pad]}
      little: {links: [proximal, middle, distal], regions: [pad]}
    object_size_mm: {dimension: diameter, min: 8, max: 30}
    pose: {pregrasp: power_pregrasp, flexion: strong, thumb_placement: wrap}
    force: "fingers squeeze the thin object into the palm; the thumb wraps over the middle phalanges of index and middle"
    description: "Tight fist round a thin rod: all fingers fully curled, the abducted thumb wraps over the fingers from the other side."
    look_alikes:
      - {id: 1, by: [object_size, flexion], rule: "Large Diameter: wide object, fingers only moderately curled. Small Diameter: thin rod, fingers fully curled, thumb overlaps the fingers."}
      - {id: 3, by: [object_size], rule: "Medium Wrap is the same hand shape on a medium diameter (about 25-55 mm): fingertips no longer reach the palm."}
      - {id: 4, by: [thumb_position], rule: "Adducted Thumb: same fist but the thumb lies along the object's side (adducted) instead of wrapping round it."}
      - {id: 5, by: [thumb_position, object_size], rule: "Light Tool: thin, light handle with the thumb adducted along it; Small Diameter wraps the thumb round for a firm grip."}
      - {id: 15, by: [thumb_position, palm_contact], rule: "Fixed Hook curls the fingers round a handle with the thumb idle and little palm load; Small Diameter wraps the thumb too and presses into the palm."}
    examples: ["gripping a broom handle", "holding a bicycle handlebar", "grasping a thin bar or rail"]

  - id: 3
    name: Medium Wrap
    aliases: [medium diameter, diagonal volar grip]
    coarse: power
    opposition: palm
    thumb: abducted
    vf1: [palm]
    vf2: [index, middle, ring, little]
    palm_contact: true
    contacts:
      thumb: {links: [proximal, distal], regions: [pad]}
      index: {links: [proximal, middle, distal], regions: [pad]}
      middle: {links: [proximal, middle, distal], regions: [pad]}
      ring: {links: [proximal, middle, distal], regions: [pad]}
      little: {links: [proximal, middle, distal], regions: [pad]}
    object_size_mm: {dimension: diameter, min: 25, max: 55}
    pose: {pregrasp: power_pregrasp, flexion: strong, thumb_placement: wrap}
    force: "fingers press the object into the palm; the thumb closes round it, often with the object lying slightly diagonal in the hand"
    description: "Wrap of a medium cylinder (a handle, a can): palm and four fingers enclose it, fingers strongly curled, thumb abducted round the opposite side."
    look_alikes:
      - {id: 1, by: [object_size, flexion], rule: "Large Diameter for wide objects with moderately curled fingers; Medium Wrap for medium ones, fingers strongly curled."}
      - {id: 2, by: [object_size, flexion], rule: "Small Diameter for thin rods: fingers reach the palm and the thumb overlaps them."}
      - {id: 4, by: [thumb_position], rule: "Adducted Thumb keeps the thumb along the object (adducted); Medium Wrap wraps it round (abducted)."}
    examples: ["holding a drink can", "gripping a hammer or tool handle", "holding a flashlight"]

  # ---------------------------------------------------------------- power, palm opposition, thumb adducted
  - id: 4
    name: Adducted Thumb
    aliases: [cylindrical grasp with adducted thumb]
    coarse: power
    opposition: palm
    thumb: adducted
    vf1: [palm]
    vf2: [index, middle, ring, little]
    vf3: [thumb]
    palm_contact: true
    contacts:
      thumb: {links: [distal], regions: [pad, side]}
      index: {links: [proximal, middle, distal], regions: [pad]}
      middle: {links: [proximal, middle, distal], regions: [pad]}
      ring: {links: [proximal, middle, distal], regions: [pad]}
      little: {links: [proximal, middle, distal], regions: [pad]}
    object_size_mm: {dimension: diameter, min: 15, max: 50}
    pose: {pregrasp: power_pregrasp, flexion: strong, thumb_placement: along}
    force: "fingers press the handle into the palm; the adducted thumb presses along/on top of the handle against a task force or torque (VF3)"
    description: "Fist round a handle with the thumb adducted, lying along or on top of the object and bracing it against the task load instead of wrapping round."
    look_alikes:
      - {id: 3, by: [thumb_position], rule: "Medium Wrap wraps the abducted thumb round the object; Adducted Thumb lays it along the object."}
      - {id: 5, by: [object_size, finger_role], rule: "Light Tool: thinner, lighter handle and the thumb's bracing is optional; Adducted Thumb: the thumb actively counters the load (VF3 required)."}
      - {id: 17, by: [finger_role], rule: "Index Finger Extension stretches the index along the handle as VF3; Adducted Thumb curls all four fingers and uses the thumb as VF3."}
    examples: ["holding a mug by its handle with the thumb on top", "gripping a screwdriver handle", "holding a beer stein"]

  - id: 5
    name: Light Tool
    aliases: [light tool grip]
    coarse: power
    opposition: palm
    thumb: adducted
    vf1: [palm]
    vf2: [index, middle, ring, little]
    vf3: [thumb]
    vf3_optional: true
    palm_contact: true
    contacts:
      thumb: {links: [distal], regions: [pad, side]}
      index: {links: [middle, distal], regions: [pad]}
      middle: {links: [proximal, middle, distal], regions: [pad]}
      ring: {links: [proximal, middle, distal], regions: [pad]}
      little: {links: [proximal, middle, distal], regions: [pad]}
    object_size_mm: {dimension: diameter, min: 6, max: 30}
    pose: {pregrasp: power_pregrasp, flexion: strong, thumb_placement: along}
    force: "fingers hold a light, thin handle against the palm; the thumb may rest along the handle to steady it (optional VF3)"
    description: "Relaxed fist on a light, thin tool: fingers curled round it against the palm, the adducted thumb resting along the handle."
    look_alikes:
      - {id: 4, by: [object_size, finger_role], rule: "Adducted Thumb grips a thicker handle with the thumb actively bracing; Light Tool holds a thin, light one, thumb merely resting."}
      - {id: 2, by: [thumb_position], rule: "Small Diameter wraps the abducted thumb over the fingers for force; Light Tool keeps it adducted along the tool."}
      - {id: 17, by: [finger_role], rule: "Index Finger Extension points the index along the tool; in Light Tool the index is curled with the others."}
    examples: ["holding a spoon or spatula to stir", "holding a light paintbrush handle", "holding a toothbrush"]

  # ---------------------------------------------------------------- precision, pad opposition, thumb abducted
  - id: 6
    name: Prismatic 4 Finger
    aliases: [four finger prismatic, prismatic four finger]
    coarse: precision
    opposition: pad
    thumb: abducted
    vf1: [thumb]
    vf2: [index, middle, ring, little]
    palm_contact: false
    contacts:
      thumb: {links: [distal], regions: [pad]}
      index: {links: [distal], regions: [pad]}
      middle: {links: [distal], regions: [pad]}
      ring: {links: [distal], regions: [pad]}
      little: {links: [distal], regions: [pad]}
    object_size_mm: {dimension: width, min: 15, max: 90}
    pose: {pregrasp: pad_pregrasp, flexion: slight, thumb_placement: opposed}
    force: "thumb pad pushes towards the four finger pads, roughly parallel to the palm"
    description: "Thumb pad against the pads of all four fingers, which stand side by side in a row along a long object; palm free."
    look_alikes:
      - {id: 7, by: [digit_count], rule: "Count the finger pads opposite the thumb: four (index..little) is Prismatic 4 Finger, three (index..ring) is Prismatic 3 Finger."}
      - {id: 12, by: [object_shape, contact_location], rule: "Precision Disk spreads the fingers round a round object's rim; Prismatic 4 Finger keeps them in a row along a long one."}
      - {id: 22, by: [thumb_position, flexion], rule: "Parallel Extension: fingers straight and the thumb adducted under a flat object; Prismatic: fingers slightly curled, thumb abducted."}
    examples: ["picking up a long bar or ruler from a table", "holding a long block by its sides", "lifting a chocolate bar"]

  - id: 7
    name: Prismatic 3 Finger
    aliases: [three finger prismatic, prismatic three finger]
    coarse: precision
    opposition: pad
    thumb: abducted
    vf1: [thumb]
    vf2: [index, middle, ring]
    palm_contact: false
    contacts:
      thumb: {links: [distal], regions: [pad]}
      index: {links: [distal], regions: [pad]}
      middle: {links: [distal], regions: [pad]}
      ring: {links: [distal], regions: [pad]}
    object_size_mm: {dimension: width, min: 10, max: 70}
    pose: {pregrasp: pad_pregrasp, flexion: slight, thumb_placement: opposed}
    force: "thumb pad pushes towards the pads of index, middle and ring, roughly parallel to the palm"
    description: "Thumb pad against three finger pads (index, middle, ring) lined up along the object; little finger and palm free."
    look_alikes:
      - {id: 6, by: [digit_count], rule: "Prismatic 4 Finger adds the little finger to the row; Prismatic 3 Finger uses index-ring only."}
      - {id: 8, by: [digit_count], rule: "Prismatic 2 Finger uses index and middle only."}
      - {id: 27, by: [object_shape, contact_location], rule: "Quadpod surrounds a small compact object with the same four digits; Prismatic 3 Finger lines the fingers up along a long object."}
    examples: ["picking up a marker lying on a table", "holding a stick of butter", "holding a narrow box by its sides"]

  - id: 8
    name: Prismatic 2 Finger
    aliases: [two finger prismatic, prismatic two finger]
    coarse: precision
    opposition: pad
    thumb: abducted
    vf1: [thumb]
    vf2: [index, middle]
    palm_contact: false
    contacts:
      thumb: {links: [distal], regions: [pad]}
      index: {links: [distal], regions: [pad]}
      middle: {links: [distal], regions: [pad]}
    object_size_mm: {dimension: width, min: 5, max: 50}
    pose: {pregrasp: pad_pregrasp, flexion: slight, thumb_placement: opposed}
    force: "thumb pad pushes towards the index and middle pads, roughly parallel to the palm"
    description: "Thumb pad against the pads of index and middle lying side by side along the object."
    look_alikes:
      - {id: 7, by: [digit_count], rule: "Prismatic 3 Finger adds the ring finger."}
      - {id: 9, by: [digit_count], rule: "Palmar Pinch uses the index alone opposite the thumb."}
      - {id: 14, by: [contact_location, object_shape], rule: "Tripod places index and middle round a small compact object (a triangle of contacts, the middle often touching with its side); Prismatic 2 Finger keeps the two pads side by side along a long object."}
    examples: ["picking up a pen lying on a table", "holding a USB stick", "lifting a chopstick"]

  - id: 9
    name: Palmar Pinch
    aliases: [pad pinch, pulp pinch]
    coarse: precision
    opposition: pad
    thumb: abducted
    vf1: [thumb]
    vf2: [index]
    palm_contact: false
    contacts:
      thumb: {links: [distal], regions: [pad]}
      index: {links: [distal], regions: [pad]}
    object_size_mm: {dimension: width, min: 1, max: 40}
    pose: {pregrasp: pad_pregrasp, flexion: slight, thumb_placement: opposed}
    force: "thumb pad and index pad squeeze towards each other"
    description: "Pad-to-pad pinch between the thumb and index distal pads; other fingers free."
    look_alikes:
      - {id: 24, by: [contact_location, flexion], rule: "Tip Pinch touches with the very fingertips (nails nearly meeting, DIP joints flexed); Palmar Pinch uses the flat pads with the fingers only slightly bent."}
      - {id: 33, by: [contact_location], rule: "Inferior Pincer presses the object lower down, against the index's middle phalanx and the thumb's distal pad, fingers nearly straight."}
      - {id: 8, by: [digit_count], rule: "Prismatic 2 Finger adds the middle finger beside the index."}
      - {id: 31, by: [coarse_class, flexion], rule: "Ring closes thumb and index into a ring round the object (power); Palmar Pinch holds it between two pads (precision)."}
    examples: ["holding a coin or card", "picking up a grape", "holding a sheet of paper"]

  - id: 10
    name: Power Disk
    aliases: [disk power grasp]
    coarse: power
    opposition: palm
    thumb: abducted
    vf1: [palm]
    vf2: [index, middle, ring, little]
    palm_contact: true
    contacts:
      thumb: {links: [proximal, distal], regions: [pad]}
      index: {links: [middle, distal], regions: [pad]}
      middle: {links: [middle, distal], regions: [pad]}
      ring: {links: [middle, distal], regions: [pad]}
      little: {links: [middle, distal], regions: [pad]}
    object_size_mm: {dimension: diameter, min: 50, max: 130}
    pose: {pregrasp: power_pregrasp, flexion: slight, thumb_placement: wrap}
    force: "palm presses on the disc's face; the spread fingers and thumb grip its rim from around the circumference"
    description: "Palm on a flat round object's face, fingers and thumb spread round its rim."
    look_alikes:
      - {id: 11, by: [object_shape], rule: "Power Sphere wraps a ball (fingers curled round it); Power Disk holds a flat disc, fingers only slightly bent at the rim."}
      - {id: 12, by: [palm_contact, coarse_class], rule: "Precision Disk holds the rim with the fingertips only, palm lifted off; Power Disk presses the palm on the face."}
      - {id: 1, by: [object_shape], rule: "Large Diameter encloses a long cylinder's side; Power Disk grips a disc by its rim."}
    examples: ["unscrewing a jar lid", "turning a large knob", "holding a hockey puck from above"]

  - id: 11
    name: Power Sphere
    aliases: [spherical power grasp]
    coarse: power
    opposition: palm
    thumb: abducted
    vf1: [palm]
    vf2: [index, middle, ring, little]
    palm_contact: true
    contacts:
      thumb: {links: [proximal, distal], regions: [pad]}
      index: {links: [proximal, middle, distal], regions: [pad]}
      middle: {links: [proximal, middle, distal], regions: [pad]}
      ring: {links: [proximal, middle, distal], regions: [pad]}
      little: {links: [proximal, middle, distal], regions: [pad]}
    object_size_mm: {dimension: diameter, min: 45, max: 110}
    pose: {pregrasp: power_pregrasp, flexion: medium, thumb_placement: wrap}
    force: "palm and the spread, curled fingers enclose the ball; the thumb closes from the opposite side"
    description: "Whole-hand wrap of a ball: palm in contact, fingers spread and curled round it, thumb opposite."
    look_alikes:
      - {id: 13, by: [palm_contact, coarse_class], rule: "Precision Sphere holds the ball with the fingertips only (palm off); Power Sphere presses it into the palm."}
      - {id: 26, by: [palm_contact, digit_count], rule: "Sphere 4 Finger: no palm contact and the little finger is not used."}
      - {id: 10, by: [object_shape], rule: "Power Disk: flat disc held at the rim; Power Sphere: a ball enclosed by curled fingers."}
      - {id: 1, by: [object_shape], rule: "Large Diameter wraps a cylinder with the fingers side by side; Power Sphere spreads them over a ball."}
    examples: ["holding an apple or orange firmly", "gripping a softball", "holding a round doorknob"]

  - id: 12
    name: Precision Disk
    aliases: [disk precision grasp]
    coarse: precision
    opposition: pad
    thumb: abducted
    vf1: [thumb]
    vf2: [index, middle, ring, little]
    palm_contact: false
    contacts:
      thumb: {links: [distal], regions: [pad]}
      index: {links: [distal], regions: [pad]}
      middle: {links: [distal], regions: [pad]}
      ring: {links: [distal], regions: [pad]}
      little: {links: [distal], regions: [pad]}
    object_size_mm: {dimension: diameter, min: 30, max: 120}
    pose: {pregrasp: pad_pregrasp, flexion: slight, thumb_placement: opposed}
    force: "the fingertip pads spread round the rim squeeze towards the disc's centre, the thumb opposite"
    description: "Fingertip grip on a disc's rim: thumb and all fingers spread around the circumference, palm lifted off."
    look_alikes:
      - {id: 10, by: [palm_contact, coarse_class], rule: "Power Disk puts the palm on the disc's face; Precision Disk touches with fingertips only."}
      - {id: 13, by: [object_shape], rule: "Precision Sphere: fingertips on a ball, fingers more curled; Precision Disk: fingertips on a flat disc's rim."}
      - {id: 27, by: [digit_count, object_size], rule: "Quadpod uses thumb+3 fingers on a small object; Precision Disk uses all five digits round a wider disc."}
      - {id: 6, by: [object_shape, contact_location], rule: "Prismatic 4 Finger lines the fingers up along a long object; Precision Disk spreads them round a circle."}
    examples: ["lifting a CD or a lid by its rim", "holding a coaster", "picking up a cookie tin lid"]

  - id: 13
    name: Precision Sphere
    aliases: [spherical precision grasp]
    coarse: precision
    opposition: pad
    thumb: abducted
    vf1: [thumb]
    vf2: [index, middle, ring, little]
    palm_contact: false
    contacts:
      thumb: {links: [distal], regions: [pad]}
      index: {links: [distal], regions: [pad]}
      middle: {links: [distal], regions: [pad]}
      ring: {links: [distal], regions: [pad]}
      little: {links: [distal], regions: [pad]}
    object_size_mm: {dimension: diameter, min: 25, max: 80}
    pose: {pregrasp: pad_pregrasp, flexion: medium, thumb_placement: opposed}
    force: "fingertip pads spread over the ball squeeze towards its centre, the thumb opposite"
    description: "Fingertip grip on a ball: thumb and all four fingers spread and curved over it, palm off."
    look_alikes:
      - {id: 11, by: [palm_contact, coarse_class], rule: "Power Sphere presses the ball into the palm."}
      - {id: 12, by: [object_shape], rule: "Precision Disk holds a flat disc's rim, fingers less curved."}
      - {id: 27, by: [digit_count, object_size], rule: "Quadpod: thumb+3 fingers on a smaller object; Precision Sphere: all five digits on a larger ball."}
      - {id: 26, by: [coarse_class, contact_location], rule: "Sphere 4 Finger wraps more of the fingers (distal and middle phalanges) round the ball for power and leaves the little finger out."}
    examples: ["holding a tennis ball with the fingertips", "picking up an orange from a bowl", "holding a billiard ball"]

  - id: 14
    name: Tripod
    aliases: [three jaw chuck, tripod pinch]
    coarse: precision
    opposition: pad
    thumb: abducted
    vf1: [thumb]
    vf2: [index, middle]
    palm_contact: false
    contacts:
      thumb: {links: [distal], regions: [pad]}
      index: {links: [distal], regions: [pad]}
      middle: {links: [distal], regions: [pad, side]}
    object_size_mm: {dimension: diameter, min: 5, max: 40}
    pose: {pregrasp: pad_pregrasp, flexion: medium, thumb_placement: opposed}
    force: "thumb, index and middle press towards a common centre from three sides"
    description: "Three-jaw chuck: thumb, index and middle fingertips surround a small compact object."
    look_alikes:
      - {id: 27, by: [digit_count], rule: "Quadpod adds the ring finger: four digits round the object."}
      - {id: 8, by: [contact_location, object_shape], rule: "Prismatic 2 Finger keeps index and middle side by side along a long object; Tripod spreads the three digits round a compact one."}
      - {id: 20, by: [opposition, contact_location], rule: "Writing Tripod holds a long thin object resting in the thumb web with the middle finger's radial side (side opposition); Tripod uses the pads of a free-standing object (pad opposition)."}
      - {id: 28, by: [coarse_class, contact_location], rule: "Sphere 3 Finger wraps the same digits further round a larger ball (middle and distal phalanges, power)."}
    examples: ["holding a bottle cap", "picking up a small ball", "holding a chess piece"]

  # ---------------------------------------------------------------- power, palm, adducted: hook
  - id: 15
    name: Fixed Hook
    aliases: [hook, hook grasp]
    coarse: power
    opposition: palm
    thumb: adducted
    vf1: [palm]
    vf2: [index, middle, ring, little]
    palm_contact: true
    contacts:
      index: {links: [middle, distal], regions: [pad]}
      middle: {links: [middle, distal], regions: [pad]}
      ring: {links: [middle, distal], regions: [pad]}
      little: {links: [middle, distal], regions: [pad]}
    object_size_mm: {dimension: diameter, min: 8, max: 40}
    pose: {pregrasp: power_pregrasp, flexion: strong, thumb_placement: idle, finger_flexion: {}}
    force: "the hooked fingers carry the load (often gravity) towards the palm; the thumb does not take part"
    description: "Fingers hooked round a handle at the middle and distal phalanges, load pulling towards the palm; thumb not involved."
    look_alikes:
      - {id: 2, by: [thumb_position, palm_contact], rule: "Small Diameter wraps the thumb round too and squeezes the object into the palm; Fixed Hook leaves the thumb idle and hangs the load on the curled fingers."}
      - {id: 30, by: [contact_location, object_shape], rule: "Palmar presses a flat object onto the palm with the finger pads; Fixed Hook curls the fingers round a bar-like handle."}
    examples: ["carrying a bag or bucket by its handle", "pulling a drawer handle", "carrying a suitcase"]

  # ---------------------------------------------------------------- intermediate, side opposition, thumb adducted
  - id: 16
    name: Lateral
    aliases: [lateral pinch, key pinch, key grip]
    coarse: intermediate
    opposition: side
    thumb: adducted
    vf1: [thumb]
    vf2: [index]
    palm_contact: false
    contacts:
      thumb: {links: [distal], regions: [pad]}
      index: {links: [middle, distal], regions: [side]}
    object_size_mm: {dimension: thickness, min: 0.5, max: 15}
    pose: {pregrasp: side_pregrasp, flexion: medium, thumb_placement: lateral}
    force: "the thumb pad presses the object onto the radial side of the curled index finger (across the palm)"
    description: "Key pinch: the object is clamped between the thumb pad and the radial side of the curled index."
    look_alikes:
      - {id: 25, by: [digit_count, thumb_position], rule: "Lateral Tripod: the middle finger's side is the opposing surface and the index rests on top, thumb abducted; Lateral: the index side alone, thumb adducted."}
      - {id: 29, by: [object_shape], rule: "Stick holds a long thin rod across the fingers; Lateral clamps a flat object (key, card)."}
      - {id: 9, by: [opposition, contact_location], rule: "Palmar Pinch uses the index pad (pad opposition); Lateral uses the index's radial side (side opposition)."}
      - {id: 32, by: [object_shape, contact_location], rule: "Ventral lays a thin tool along the palmar side of the fingers under the thumb; Lateral clamps a flat object at the index's side."}
    examples: ["turning a key in a lock", "holding a credit card", "holding a plate's edge"]

  - id: 17
    name: Index Finger Extension
    aliases: [index extension, pointing grip]
    coarse: power
    opposition: palm
    thumb: adducted
    vf1: [palm]
    vf2: [middle, ring, little]
    vf3: [index]
    palm_contact: true
    contacts:
      thumb: {links: [distal], regions: [pad, side]}
      index: {links: [middle, distal], regions: [pad]}
      middle: {links: [proximal, middle, distal], regions: [pad]}
      ring: {links: [proximal, middle, distal], regions: [pad]}
      little: {links: [proximal, middle, distal], regions: [pad]}
    object_size_mm: {dimension: diameter, min: 10, max: 40}
    pose: {pregrasp: power_pregrasp, flexion: strong, thumb_placement: along, finger_flexion: {index: extended}}
    force: "middle, ring and little hold the handle against the palm; the extended index presses along the handle to direct a task force (VF3)"
    description: "Fist of middle, ring and little round a handle, the index stretched along its top to push or aim it; thumb adducted along the side."
    look_alikes:
      - {id: 5, by: [finger_role, flexion], rule: "Light Tool curls the index with the others; Index Finger Extension stretches it along the tool."}
      - {id: 4, by: [finger_role], rule: "Adducted Thumb braces with the thumb (VF3); Index Finger Extension braces with the index."}
    examples: ["cutting with a kitchen knife", "holding a paring knife or a scalpel handle", "pointing a drill or spray gun trigger"]

  # ---------------------------------------------------------------- power, pad opposition, thumb abducted
  - id: 18
    name: Extension Type
    aliases: [extension grip, extension grasp]
    coarse: power
    opposition: pad
    thumb: abducted
    vf1: [thumb]
    vf2: [index, middle, ring]
    palm_contact: false
    contacts:
      thumb: {links: [proximal, distal], regions: [pad]}
      index: {links: [proximal, middle, distal], regions: [pad]}
      middle: {links: [proximal, middle, distal], regions: [pad]}
      ring: {links: [proximal, middle, distal], regions: [pad]}
      little: {links: [middle, distal], regions: [pad]}
    optional_digits: [little]
    object_size_mm: {dimension: thickness, min: 3, max: 40}
    pose: {pregrasp: open, flexion: extended, thumb_placement: opposed}
    force: "the straight fingers push up from under a wide flat object and the thumb presses down on it from above"
    description: "A wide flat object gripped between the thumb on one face and the straight (extended) index, middle and ring on the other; little finger may help; palm free."
    look_alikes:
      - {id: 22, by: [thumb_position, coarse_class], rule: "Parallel Extension: precision grip with the thumb adducted under the fingertips; Extension Type: power grip, thumb abducted, whole finger length in contact."}
      - {id: 26, by: [flexion, object_shape], rule: "Sphere 4 Finger curls the same fingers round a ball; Extension Type keeps them straight under a flat object."}
      - {id: 19, by: [flexion, contact_location], rule: "Distal Type flexes the fingers and loads their distal parts and sides; Extension Type keeps the fingers extended, loading their whole palmar side."}
    examples: ["holding a large plate or tray edge", "carrying a book or laptop by its edge", "holding a thick board"]
    decision:
      field: vf2
      reference: "2-5 (source A; reference marks the row disputed, source B gives 2-4)"
      chosen: "2-4 (index, middle, ring), little finger optional"
      reason: "Two of three independent transcriptions (source B and a per-type encoding in a public hand-evaluation benchmark) put the little finger outside VF2; the hand shape is defined by straight fingers, and the little finger may help on wide objects, so it is kept as an optional contact."

  - id: 19
    name: Distal Type
    aliases: [distal grasp, distal]
    coarse: power
    opposition: pad
    thumb: abducted
    vf1: [thumb]
    vf2: [index, middle, ring, little]
    palm_contact: false
    contacts:
      thumb: {links: [middle, distal], regions: [pad]}
      index: {links: [middle], regions: [side, pad]}
      middle: {links: [proximal, distal], regions: [side, pad]}
      ring: {links: [proximal, distal], regions: [side, pad]}
      little: {links: [proximal, distal], regions: [side, pad]}
    object_size_mm: {dimension: width, min: 10, max: 60}
    pose: {pregrasp: pad_pregrasp, flexion: medium, thumb_placement: opposed}
    force: "the thumb presses against the flexed fingers, whose distal parts and sides (below the pads) carry the object; no palm"
    description: "Power grip with the fingers flexed, the object carried by the parts of the fingers below the pads (sides and distal/proximal phalanges) against the thumb, palm not touching, e.g. scissor-like handles."
    look_alikes:
      - {id: 26, by: [contact_location, object_shape], rule: "Sphere 4 Finger wraps the finger pads round a ball; Distal Type holds a handle-like object with the finger sides and phalanges below the pads."}
      - {id: 18, by: [flexion], rule: "Extension Type keeps the fingers straight under a flat object."}
      - {id: 13, by: [coarse_class, contact_location], rule: "Precision Sphere uses the fingertip pads only."}
    examples: ["holding scissors by the handles", "holding a pair of tongs", "gripping a spray bottle trigger"]

  # ---------------------------------------------------------------- precision / intermediate, side opposition
  - id: 20
    name: Writing Tripod
    aliases: [dynamic tripod, pen grip, writing grip]
    coarse: precision
    opposition: side
    thumb: abducted
    vf1: [thumb]
    vf2: [middle]
    palm_contact: false
    contacts:
      thumb: {links: [distal], regions: [pad]}
      index: {links: [distal], regions: [pad]}
      middle: {links: [distal], regions: [side]}
    object_size_mm: {dimension: diameter, min: 4, max: 16}
    pose: {pregrasp: side_pregrasp, flexion: medium, thumb_placement: opposed}
    force: "the thumb pad pushes the pen onto the radial side of the middle finger's distal phalanx (side opposition); the index pad presses from above; the pen rests in the thumb web"
    description: "Pen grip: a long thin object lies obliquely in the thumb web, held between the thumb pad and the radial side of the middle finger, steered by the index pad on top."
    look_alikes:
      - {id: 14, by: [opposition, contact_location], rule: "Tripod: pad opposition with three fingertip pads on a compact object; Writing Tripod: side of the middle finger, object long and resting in the web."}
      - {id: 25, by: [object_shape, coarse_class], rule: "Lateral Tripod holds a short object with the same three digits, not resting in the web (intermediate)."}
      - {id: 21, by: [digit_count], rule: "Tripod Variation adds the ring finger to the side opposition."}
    examples: ["writing with a pen or pencil", "holding a paintbrush to paint", "holding a stylus"]
    decision:
      field: vf2
      reference: "3 (source B; source A gives 2)"
      chosen: "3 (middle finger); index recorded as an extra contact digit"
      reason: "Feix file the type under side opposition, and the only side surface opposing the thumb is the radial side of the middle finger; the index pad presses on top and is kept as a contact, not as VF2. A third transcription agrees (it counts the index only as an exception because it touches)."

  - id: 21
    name: Tripod Variation
    aliases: [tripod variant]
    coarse: intermediate
    opposition: side
    thumb: abducted
    vf1: [thumb]
    vf2: [middle, ring]
    palm_contact: false
    contacts:
      thumb: {links: [distal], regions: [pad]}
      index: {links: [distal], regions: [pad]}
      middle: {links: [distal], regions: [side]}
      ring: {links: [distal], regions: [side]}
    object_size_mm: {dimension: diameter, min: 4, max: 25}
    pose: {pregrasp: side_pregrasp, flexion: medium, thumb_placement: opposed}
    force: "the thumb presses the object onto the radial sides of middle and ring; the index steadies it from above"
    description: "Variant of the writing tripod with the object held against the sides of middle and ring by the thumb, the index on top."
    look_alikes:
      - {id: 20, by: [digit_count], rule: "Writing Tripod opposes the thumb to the middle finger's side only."}
      - {id: 25, by: [digit_count], rule: "Lateral Tripod opposes the thumb to the middle finger alone."}
    examples: ["holding chopsticks (the lower stick)", "holding a thin brush at an angle", "holding a cigarette-sized rod"]

  - id: 22
    name: Parallel Extension
    aliases: [parallel extension grip, platform pinch]
    coarse: precision
    opposition: pad
    thumb: adducted
    vf1: [thumb]
    vf2: [index, middle, ring, little]
    palm_contact: false
    contacts:
      thumb: {links: [distal], regions: [pad]}
      index: {links: [middle, distal], regions: [pad]}
      middle: {links: [middle, distal], regions: [pad]}
      ring: {links: [middle, distal], regions: [pad]}
      little: {links: [middle, distal], regions: [pad]}
    object_size_mm: {dimension: thickness, min: 1, max: 30}
    pose: {pregrasp: open, flexion: extended, thumb_placement: opposed}
    force: "the adducted thumb pad presses against the pads of the straight fingers (flexed only at the MCP joints)"
    description: "Flat object clamped between the adducted thumb pad and the pads of the four straight fingers, bent only at the knuckles."
    look_alikes:
      - {id: 18, by: [thumb_position, coarse_class], rule: "Extension Type: power grip, thumb abducted, whole finger length loaded."}
      - {id: 6, by: [flexion, thumb_position], rule: "Prismatic 4 Finger bends the fingers and abducts the thumb."}
    examples: ["holding a sheet of paper or a book page", "holding a thin box flat", "holding a playing card deck from the side"]

  - id: 23
    name: Adduction Grip
    aliases: [adduction grasp, scissor grip between fingers]
    coarse: intermediate
    opposition: side
    thumb: abducted
    vf1: [index]
    vf2: [middle]
    palm_contact: false
    contacts:
      index: {links: [proximal, middle], regions: [side]}
      middle: {links: [proximal, middle], regions: [side]}
    object_size_mm: {dimension: diameter, min: 2, max: 20}
    pose: {pregrasp: open, flexion: slight, thumb_placement: idle}
    force: "index and middle squeeze the object between their facing sides (adduction of the fingers)"
    description: "The object is held between the sides of the index and middle fingers; thumb not involved."
    look_alikes:
      - {id: 16, by: [finger_role], rule: "Lateral opposes the thumb to the index side; Adduction Grip opposes index to middle with the thumb free."}
      - {id: 29, by: [finger_role], rule: "Stick uses the thumb against the index side."}
    examples: ["holding a cigarette between the fingers", "parking a pen between the fingers", "holding a small card between two fingers"]
    decision:
      field: vf2
      reference: "2 (not marked disputed; the reference note says the object is held between index and middle)"
      chosen: "3 (middle finger)"
      reason: "VF1 and VF2 are the two sides of one opposition and cannot be the same digit; the reference's own note and an independent transcription give index (2) against middle (3)."

  - id: 24
    name: Tip Pinch
    aliases: [tip pinch grasp, fingertip pinch]
    coarse: precision
    opposition: pad
    thumb: abducted
    vf1: [thumb]
    vf2: [index]
    palm_contact: false
    contacts:
      thumb: {links: [tip], regions: [tip]}
      index: {links: [tip], regions: [tip]}
    object_size_mm: {dimension: width, min: 0.3, max: 12}
    pose: {pregrasp: pad_pregrasp, flexion: strong, thumb_placement: opposed}
    force: "thumb tip and index tip squeeze towards each other"
    description: "The very tips of thumb and index meet on a tiny object, both distal joints flexed."
    look_alikes:
      - {id: 9, by: [contact_location, flexion], rule: "Palmar Pinch uses the flat pads with the fingers only slightly bent."}
      - {id: 33, by: [contact_location], rule: "Inferior Pincer uses the index's middle phalanx and the thumb's distal pad."}
    examples: ["picking up a needle or pin", "pulling out a hair or splinter", "picking up a grain of rice"]

  - id: 25
    name: Lateral Tripod
    aliases: [lateral tripod grasp]
    coarse: intermediate
    opposition: side
    thumb: abducted
    vf1: [thumb]
    vf2: [middle]
    palm_contact: false
    contacts:
      thumb: {links: [distal], regions: [pad]}
      index: {links: [distal], regions: [pad]}
      middle: {links: [middle, distal], regions: [side]}
    object_size_mm: {dimension: diameter, min: 8, max: 40}
    pose: {pregrasp: side_pregrasp, flexion: medium, thumb_placement: opposed}
    force: "the thumb pad presses the object onto the radial side of the middle finger; the index pad stabilises it from above"
    description: "A short object pressed by the thumb against the side of the curled middle finger, index resting on top; not resting in the thumb web."
    look_alikes:
      - {id: 16, by: [digit_count, thumb_position], rule: "Lateral uses the index side alone with the thumb adducted."}
      - {id: 20, by: [object_shape, coarse_class], rule: "Writing Tripod holds a long thin object resting in the thumb web."}
      - {id: 14, by: [opposition, contact_location], rule: "Tripod touches with three pads (pad opposition); Lateral Tripod uses the middle finger's side."}
    examples: ["unscrewing a small bottle cap", "holding a matchbox", "turning a small dial"]
    decision:
      field: thumb
      reference: "abducted (source B; source A gives adducted)"
      chosen: "abducted"
      reason: "The thumb pad has to reach across to the middle finger's side, which needs an abducted thumb; an adducted thumb would make the type indistinguishable from Lateral apart from the digit count. A third transcription also gives abducted."

  - id: 26
    name: Sphere 4 Finger
    aliases: [four finger sphere, sphere four finger]
    coarse: power
    opposition: pad
    thumb: abducted
    vf1: [thumb]
    vf2: [index, middle, ring]
    palm_contact: false
    contacts:
      thumb: {links: [distal], regions: [pad]}
      index: {links: [middle, distal], regions: [pad]}
      middle: {links: [middle, distal], regions: [pad]}
      ring: {links: [middle, distal], regions: [pad]}
    object_size_mm: {dimension: diameter, min: 30, max: 80}
    pose: {pregrasp: pad_pregrasp, flexion: medium, thumb_placement: opposed}
    force: "index, middle and ring curl round the ball (distal and middle phalanges) against the thumb; palm off"
    description: "A ball held in the curled index, middle and ring against the thumb, without palm contact; little finger free."
    look_alikes:
      - {id: 28, by: [digit_count], rule: "Sphere 3 Finger uses index and middle only."}
      - {id: 11, by: [palm_contact, digit_count], rule: "Power Sphere presses the ball into the palm with all four fingers."}
      - {id: 27, by: [coarse_class, contact_location], rule: "Quadpod touches with the fingertip pads only, on a smaller object (precision)."}
      - {id: 13, by: [digit_count, contact_location], rule: "Precision Sphere uses all five fingertip pads."}
    examples: ["holding a tennis ball to throw", "holding a peach", "holding a round jar from above"]

  - id: 27
    name: Quadpod
    aliases: [four jaw chuck]
    coarse: precision
    opposition: pad
    thumb: abducted
    vf1: [thumb]
    vf2: [index, middle, ring]
    palm_contact: false
    contacts:
      thumb: {links: [distal], regions: [pad]}
      index: {links: [distal], regions: [pad]}
      middle: {links: [distal], regions: [pad]}
      ring: {links: [distal], regions: [pad, side]}
    object_size_mm: {dimension: diameter, min: 10, max: 50}
    pose: {pregrasp: pad_pregrasp, flexion: medium, thumb_placement: opposed}
    force: "thumb, index, middle and ring fingertips press towards a common centre"
    description: "Four-jaw chuck: the thumb and the index, middle and ring fingertips surround a small compact object."
    look_alikes:
      - {id: 14, by: [digit_count], rule: "Tripod uses thumb, index and middle only."}
      - {id: 13, by: [digit_count, object_size], rule: "Precision Sphere adds the little finger on a larger ball."}
      - {id: 7, by: [object_shape, contact_location], rule: "Prismatic 3 Finger lines the same fingers up along a long object."}
      - {id: 26, by: [coarse_class, contact_location], rule: "Sphere 4 Finger wraps the fingers further round (middle phalanges too) for power."}
    examples: ["holding an egg", "picking up a walnut", "holding a small jar lid"]

  - id: 28
    name: Sphere 3 Finger
    aliases: [three finger sphere, sphere three finger]
    coarse: power
    opposition: pad
    thumb: abducted
    vf1: [thumb]
    vf2: [index, middle]
    palm_contact: false
    contacts:
      thumb: {links: [distal], regions: [pad]}
      index: {links: [middle, distal], regions: [pad]}
      middle: {links: [middle, distal], regions: [pad]}
    object_size_mm: {dimension: diameter, min: 25, max: 65}
    pose: {pregrasp: pad_pregrasp, flexion: medium, thumb_placement: opposed}
    force: "index and middle curl round the ball against the thumb; palm off"
    description: "A ball held in the curled index and middle against the thumb, ring and little free, palm off."
    look_alikes:
      - {id: 26, by: [digit_count], rule: "Sphere 4 Finger adds the ring finger."}
      - {id: 14, by: [coarse_class, contact_location], rule: "Tripod touches a smaller object with the fingertip pads only (precision)."}
    examples: ["holding a golf ball", "holding a small apple", "holding a lime"]

  - id: 29
    name: Stick
    aliases: [stick grip]
    coarse: intermediate
    opposition: side
    thumb: adducted
    vf1: [thumb]
    vf2: [index]
    palm_contact: false
    contacts:
      thumb: {links: [distal], regions: [pad]}
      index: {links: [proximal, middle], regions: [side]}
    object_size_mm: {dimension: diameter, min: 4, max: 25}
    pose: {pregrasp: side_pregrasp, flexion: medium, thumb_placement: lateral}
    force: "the thumb pad presses a long thin object onto the radial side of the index's proximal and middle phalanges"
    description: "A long thin object runs across the radial side of the index, pressed on by the thumb pad."
    look_alikes:
      - {id: 16, by: [object_shape, contact_location], rule: "Lateral clamps a flat object at the index's middle/distal side; Stick holds a rod across the index's proximal part."}
      - {id: 32, by: [contact_location], rule: "Ventral lays the object along the palmar side of the fingers."}
      - {id: 23, by: [finger_role], rule: "Adduction Grip holds it between index and middle without the thumb."}
    examples: ["holding a billiard cue's bridge end", "holding a drumstick loosely", "holding a chopstick"]

  - id: 30
    name: Palmar
    aliases: [palmar grasp, flat hand grasp]
    coarse: power
    opposition: palm
    thumb: adducted
    vf1: [palm]
    vf2: [index, middle, ring, little]
    palm_contact: true
    contacts:
      thumb: {links: [distal], regions: [side]}
      index: {links: [middle, distal], regions: [pad]}
      middle: {links: [middle, distal], regions: [pad]}
      ring: {links: [middle, distal], regions: [pad]}
      little: {links: [middle, distal], regions: [pad]}
    object_size_mm: {dimension: thickness, min: 5, max: 60}
    pose: {pregrasp: power_pregrasp, flexion: slight, thumb_placement: along}
    force: "the finger pads press a flat object onto the palm; the thumb lies adducted along its edge"
    description: "A flat or boxy object pressed flat onto the palm by the finger pads, thumb adducted along the side."
    look_alikes:
      - {id: 15, by: [contact_location, object_shape], rule: "Fixed Hook curls the fingers round a bar-like handle."}
      - {id: 18, by: [palm_contact, opposition], rule: "Extension Type holds a flat object between thumb and straight fingers without the palm."}
      - {id: 22, by: [palm_contact, opposition], rule: "Parallel Extension clamps it between thumb and finger pads, palm free."}
    examples: ["holding a smartphone flat in the palm", "carrying a book against the palm", "holding a remote control"]

  - id: 31
    name: Ring
    aliases: [ring grasp, circular grasp]
    coarse: power
    opposition: pad
    thumb: abducted
    vf1: [thumb]
    vf2: [index]
    palm_contact: false
    contacts:
      thumb: {links: [proximal, distal], regions: [pad]}
      index: {links: [proximal, middle, distal], regions: [pad]}
    object_size_mm: {dimension: diameter, min: 15, max: 60}
    pose: {pregrasp: pad_pregrasp, flexion: strong, thumb_placement: wrap}
    force: "thumb and index close round the object into a ring and squeeze it"
    description: "Thumb and index encircle a cylindrical object like a ring; the other fingers are free."
    look_alikes:
      - {id: 9, by: [coarse_class, flexion], rule: "Palmar Pinch holds an object between two pads; Ring encircles it with both digits' whole length."}
      - {id: 2, by: [digit_count, palm_contact], rule: "Small Diameter closes all fingers and the palm round the rod."}
    examples: ["holding a glass by its stem", "holding a jar at its neck", "grasping a bottle neck to pour"]

  - id: 32
    name: Ventral
    aliases: [ventral grip]
    coarse: intermediate
    opposition: side
    thumb: adducted
    vf1: [thumb]
    vf2: [index]
    palm_contact: false
    contacts:
      thumb: {links: [distal], regions: [pad]}
      index: {links: [middle, distal], regions: [side, pad]}
      middle: {links: [middle, distal], regions: [pad]}
    optional_digits: [middle]
    object_size_mm: {dimension: diameter, min: 3, max: 20}
    pose: {pregrasp: side_pregrasp, flexion: slight, thumb_placement: lateral}
    force: "the thumb pad presses a thin tool against the radial/palmar side of the index; the tool lies along the ventral side of the fingers"
    description: "A thin tool lies along the palmar (ventral) side of the fingers and is pressed by the thumb onto the index's side."
    look_alikes:
      - {id: 29, by: [contact_location], rule: "Stick holds the rod across the index's proximal side."}
      - {id: 16, by: [object_shape, contact_location], rule: "Lateral clamps a flat object at the index side with the index curled."}
    examples: ["holding a table knife to spread", "holding a thin ruler under the thumb", "holding a letter opener"]

  - id: 33
    name: Inferior Pincer
    aliases: [inferior pincer grasp]
    coarse: precision
    opposition: pad
    thumb: abducted
    vf1: [thumb]
    vf2: [index]
    palm_contact: false
    contacts:
      thumb: {links: [middle, distal], regions: [pad]}
      index: {links: [middle, distal], regions: [pad]}
    object_size_mm: {dimension: width, min: 2, max: 25}
    pose: {pregrasp: pad_pregrasp, flexion: slight, thumb_placement: opposed}
    force: "the object is squeezed low between the thumb's pad and the index's middle/distal phalanx, fingers nearly straight"
    description: "Pincer with the object held low, between the pad of the thumb and the middle-to-distal palmar side of a nearly straight index."
    look_alikes:
      - {id: 9, by: [contact_location], rule: "Palmar Pinch uses the index's distal pad."}
      - {id: 24, by: [contact_location, flexion], rule: "Tip Pinch meets fingertip to fingertip with flexed distal joints."}
    examples: ["picking up a small toy block", "holding a cracker", "picking up a cube of cheese"]
