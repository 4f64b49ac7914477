; The Minitaur domain with one requirement left out: `jump` does not ask that the robot hold
; nothing. A jump while holding a body is no kind of step (docs/execution.md): the search must
; not make one, and `c3c validate` must reject it (tests/validate.rs).
(define (domain minitaur)
  (:requirements :c3)

  ;; State variables. `:world` binds a variable to the geometric world model, which is how
  ;; the contract providers see poses, supports and what the robot holds.
  (:variables
    (pose ?b - (either robot movable)) - pose    :world pose
    (on ?b - (either robot movable)) - body      :world support
    (holding ?r - robot) - (either movable none) :world holding)

  ;; Contract functions, with typed signatures.
  (:contract reachable      ; the reactive layer can walk the robot from ?from to ?to
    :parameters (?r - robot ?s - body ?from - pose ?to - pose)
    :provider motion)
  (:contract pushable       ; ... or push ?m, held, from where it is to ?to
    :parameters (?r - robot ?s - body ?m - movable ?rfrom - pose ?mfrom - pose ?to - pose)
    :provider carry)
  (:contract leap           ; a jump within the height and distance limits
    :parameters (?r - robot ?from - body ?to - body ?takeoff - pose ?landing - pose
                 ?max-height - real ?max-distance - real)
    :provider jump)
  (:contract over-clear     ; nothing under the flight path rises above ?max-obstacle-height
                            ; over the higher of the two surfaces
    :parameters (?r - robot ?from - body ?to - body ?takeoff - pose ?landing - pose
                 ?max-obstacle-height - real)
    :provider flight)
  (:contract free-on        ; the robot or a body fits at ?p on ?s, clear of everything there
    :parameters (?b - (either robot movable) ?s - body ?p - pose)
    :provider clear)
  (:contract fits-on        ; ... clear of the static bodies there
    :parameters (?b - (either robot movable) ?s - body ?p - pose)
    :provider within)
  (:contract grip           ; the robot at ?p is in contact with ?m
    :parameters (?r - robot ?m - movable ?p - pose)
    :provider touching)
  (:contract in-region      ; for goals: the robot or a body at ?p lies inside region ?g
    :parameters (?b - (either robot movable) ?p - pose ?g - region)
    :provider in-region)

  ;; Samplers: where continuous parameters come from, and what each sample guarantees.
  (:sampler robot-spot
    :inputs (?r - robot ?s - body)
    :outputs (?p - pose)
    :provider placement
    :certified (fits-on ?r ?s ?p))
  (:sampler object-spot
    :inputs (?m - movable ?s - body)
    :outputs (?p - pose)
    :provider placement
    :certified (fits-on ?m ?s ?p))
  (:sampler contact-spot
    :inputs (?r - robot ?m - movable)
    :outputs (?p - pose)
    :provider contact
    :certified (grip ?r ?m ?p))
  (:sampler landing-spot
    :inputs (?r - robot ?from - body ?to - body ?reach - real)
    :outputs (?p - pose)
    :provider landing
    :certified (fits-on ?r ?to ?p))

  ;; move(base, p_target): walk on the current support.
  (:action move
    :parameters (?r - robot ?s - body ?p - pose)
    :sample ((?p (robot-spot ?r ?s)))
    :requirement (and (= (on ?r) ?s)
                      (= (holding ?r) none)
                      (fits-on ?r ?s ?p)
                      (reachable ?r ?s (pose ?r) ?p))
    :effect (assign (pose ?r) ?p))

  ;; jump(from, to, p_target): from the current pose onto another surface.
  (:action jump
    :parameters (?r - robot ?from - body ?to - body ?p - pose)
    :sample ((?p (landing-spot ?r ?from ?to (max-jump-distance ?r))))
    :requirement (and (= (on ?r) ?from)
                      (leap ?r ?from ?to (pose ?r) ?p (max-jump-height ?r) (max-jump-distance ?r))
                      ; the apex is certain to clear only the higher of the two surfaces: a
                      ; body under the flight may be no taller than that
                      (over-clear ?r ?from ?to (pose ?r) ?p 0)
                      (fits-on ?r ?to ?p)
                      (free-on ?r ?to ?p))
    :effect (and (assign (on ?r) ?to)
                 (assign (pose ?r) ?p)))

  ;; grasp(base, obj, p_mount): walk to a contact pose of the object and take hold of it.
  (:action grasp
    :parameters (?r - robot ?s - body ?m - movable ?c - pose)
    :sample ((?c (contact-spot ?r ?m)))
    :requirement (and (= (on ?r) ?s)
                      (= (on ?m) ?s)
                      (= (holding ?r) none)
                      (grip ?r ?m ?c)
                      (free-on ?r ?s ?c)
                      (reachable ?r ?s (pose ?r) ?c))
    :effect (and (assign (pose ?r) ?c)
                 (assign (holding ?r) ?m)))

  ;; push(base, obj, p_target): move the held object, rigidly with the robot, to ?q.
  (:action push
    :parameters (?r - robot ?s - body ?m - movable ?q - pose)
    :sample ((?q (object-spot ?m ?s)))
    :requirement (and (= (on ?r) ?s)
                      (= (holding ?r) ?m)
                      (fits-on ?m ?s ?q)
                      (pushable ?r ?s ?m (pose ?r) (pose ?m) ?q))
    :effect (and (assign (pose ?m) ?q)
                 (assign (pose ?r) (compose ?q (relative (pose ?m) (pose ?r))))))

  ;; release(base, obj, p_robot): let go of the object and walk away to ?p.
  (:action release
    :parameters (?r - robot ?s - body ?m - movable ?p - pose)
    :sample ((?p (robot-spot ?r ?s)))
    :requirement (and (= (on ?r) ?s)
                      (= (holding ?r) ?m)
                      (fits-on ?r ?s ?p)
                      (reachable ?r ?s (pose ?r) ?p))
    :effect (and (assign (holding ?r) none)
                 (assign (pose ?r) ?p))))
