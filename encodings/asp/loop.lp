% The closed loop and an LTLf formula on its finite traces, solved incrementally.
% Semantics: proactive_logic/loop/closed_loop.py (the loop) and
% proactive_logic/ltlf/semantics.py (the formula); see encodings/README.md.
%
% Input facts (written by proactive_logic.loop.asp_check.loop_facts; states are integers,
% names are strings):
%   init(S)                 the trace starts in decision state S
%   state(S)                S is a decision state some trace reaches within the horizon
%   chooses(S,A)            the policy enacts action A at S now (did(A) holds at S)
%   result(S,A,R)           R is a result of enacting A at S
%   ignorable(S)            the human may ignore what the robot enacts at S: S itself is an outcome too
%   free(R,T)               T is a free-run successor of R
%   holds(S,P)              atom P (a string) holds in S (only the formula's atoms are listed)
%   intends(S,G)            Algorithm 1 recognizes goal G at S (for some human)
%   intends(S,H,G)          ... for human H (the one human of a scenario is "human")
%   value(S,Q,V)            Q in {des, eq}: Des(S), Eq(S,K) is V / den (den: see below)
%   the formula, one node per subformula F (integers), root(F):
%     top(F) bottom(F) prop(F,P) event(F,A) intention(F,G) intention(F,H,G) compare(F,Q,Op,C)
%     neg(F,G) conj(F,G,H) disj(F,G,H) impl(F,G,H) next(F,G) eventually(F,G) always(F,G) until(F,G,H)
%     with Op in {lt, le, gt, ge, eq, ne} and C an integer over den.
% Constant: h, the horizon (positions 0..h).
% Output: at(I,S) the decision state at position I, post(I,R) the outcome of the robot's turn there.
%
% Program parts, in clingo's incremental-mode convention: base and check(0), then step(1),
% check(1), ..., step(h), check(h) (proactive_logic/loop/asp_check.py drives them).  step(t) extends the trace to position
% t; with the external query(t) true, check(t) asks for a maximal trace of t+1 positions on
% which the root fails at position 0.  The first t with a model gives a shortest
% counterexample.  The formula is evaluated on the trace as it is at t, so v/3 carries the
% trace's last position: v(F,I,t) -- F holds at position I of the trace that ends at t.

#program base.
acts(S) :- chooses(S,_).
after(S,R) :- chooses(S,A), result(S,A,R).
after(S,S) :- chooses(S,_), ignorable(S).
after(S,S) :- state(S), not acts(S).
continues(R) :- free(R,_).
at(0,S) :- init(S).
1 { post(0,R) : after(S,R) } 1 :- at(0,S).

#program step(t).
1 { at(t,T) : free(R,T) } 1 :- post(t-1,R), continues(R), t <= h.
1 { post(t,R) : after(S,R) } 1 :- at(t,S).

#program check(t).
ends(t) :- post(t,R), not continues(R).
ends(t) :- at(t,_), t = h.

pos(I,t) :- at(I,_), I <= t.
v(F,I,t) :- top(F), pos(I,t).
v(F,I,t) :- prop(F,P), at(I,S), holds(S,P), pos(I,t).
v(F,I,t) :- event(F,A), at(I,S), chooses(S,A), pos(I,t).
v(F,I,t) :- intention(F,G), at(I,S), intends(S,G), pos(I,t).
v(F,I,t) :- intention(F,H,G), at(I,S), intends(S,H,G), pos(I,t).
v(F,I,t) :- compare(F,Q,lt,C), at(I,S), value(S,Q,V), V <  C, pos(I,t).
v(F,I,t) :- compare(F,Q,le,C), at(I,S), value(S,Q,V), V <= C, pos(I,t).
v(F,I,t) :- compare(F,Q,gt,C), at(I,S), value(S,Q,V), V >  C, pos(I,t).
v(F,I,t) :- compare(F,Q,ge,C), at(I,S), value(S,Q,V), V >= C, pos(I,t).
v(F,I,t) :- compare(F,Q,eq,C), at(I,S), value(S,Q,V), V =  C, pos(I,t).
v(F,I,t) :- compare(F,Q,ne,C), at(I,S), value(S,Q,V), V != C, pos(I,t).
v(F,I,t) :- neg(F,G), pos(I,t), not v(G,I,t).
v(F,I,t) :- conj(F,G,H), v(G,I,t), v(H,I,t).
v(F,I,t) :- disj(F,G,H), v(G,I,t).
v(F,I,t) :- disj(F,G,H), v(H,I,t).
v(F,I,t) :- impl(F,G,H), pos(I,t), not v(G,I,t).
v(F,I,t) :- impl(F,G,H), v(H,I,t).
v(F,I,t) :- next(F,G), pos(I,t), v(G,I+1,t).
v(F,I,t) :- eventually(F,G), v(G,I,t).
v(F,I,t) :- eventually(F,G), pos(I,t), v(F,I+1,t).
v(F,t,t) :- always(F,G), v(G,t,t).
v(F,I,t) :- always(F,G), v(G,I,t), v(F,I+1,t).
v(F,I,t) :- until(F,G,H), v(H,I,t).
v(F,I,t) :- until(F,G,H), v(G,I,t), v(F,I+1,t).

#external query(t).
:- query(t), not ends(t).
:- query(t), root(F), v(F,0,t).

#show at/2.
#show post/2.
