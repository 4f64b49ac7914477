; SYNTAX TEST "source.c3" "a contract and an action"
  (:contract grip :parameters (?r - robot ?m - movable) :provider touching)
;  ^^^^^^^^^ keyword.other.section.c3
;                              ^^ variable.parameter.c3
;                                   ^^^^^ support.type.builtin.c3
;                                                       ^^^^^^^^^ entity.other.attribute-name.c3
  (:action push :effect (and (assign (pose ?m) ?q)))
;                        ^^^ keyword.operator.c3
;                                          ^^ variable.parameter.c3
;                                              ^^ variable.parameter.c3
