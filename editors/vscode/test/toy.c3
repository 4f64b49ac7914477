; SYNTAX TEST "source.c3" "the toy problem's world and goal"
(define (problem toy)
;^^^^^^ keyword.control.define.c3
;        ^^^^^^^ keyword.control.define.c3
  (:domain minitaur)
;  ^^^^^^^ keyword.other.section.c3
  (:world
    (movable cart :on ground :z 1 :pose (3 1.5 0) :box (1.2 1.2)))
;    ^^^^^^^ storage.type.world.c3
;            ^^^^ entity.name.c3
;                 ^^^ entity.other.attribute-name.c3
;                               ^ constant.numeric.c3
;                                          ^^^ constant.numeric.c3
  (:goal (= (on minitaur) goal))) ; reach the platform
;         ^ keyword.operator.c3
;                                 ^^^^^^^^^^^^^^^^^^^^ comment.line.semicolon.c3
