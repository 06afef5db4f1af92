%%% eqm.lp -- F^k, Bnf, Opp_0 .. Opp_6, Eq and EqM's argmax set over an explicit system.
%%%
%%% Input (facts; state and action names are any terms, e.g. strings):
%%%   state(S)         S is a state
%%%   des(S,D)         Des(S) * den = D, an integer in 0..den
%%%   free(S,T)        the free-run can go from S to T
%%%   action(A)        A is a (ground) action scheme
%%%   result(A,S,T)    A is applicable in S and T is one of its results
%%%   current(S)       evaluate EqM at S
%%% Constants:
%%%   horizon          the look-ahead K >= 0
%%%   den              the common denominator of all Des values (Des = D/den)
%%%   sup_empty        max over an empty set, scaled by den (default 0)
%%%   inf_empty        min over an empty set, scaled by den (default 0)
%%%   inapplicable     the benefit of an action not applicable, scaled (default 0)
%%%   stutter          1: a state without successor loops on itself; 0 (default): it has no future
%%% Output:
%%%   opp(I,A,S,K,Deg,Ben)  Opp_I(A,S,K) = Deg/den with benefit term Ben/den, for the pool
%%%                         (I = 0, K = 0) and (I = 1..6, K = 1..horizon), every current S
%%%   eq(S,E)               Eq(S, horizon) = E/den
%%%   argmax(S,I,A,K)       the opportunities of maximal degree > 0 (Algorithm 2's argmax)
%%% Conventions: proactive_logic/model/conventions.py (these constants are its parameters).

#const horizon = 0.
#const den = 1.
#const sup_empty = 0.
#const inf_empty = 0.
#const inapplicable = 0.
#const stutter = 0.

%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%
%%% The free-run and its futures F^k
%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%

has_free(S) :- free(S,_).
succ(S,T) :- free(S,T).
succ(S,S) :- state(S), not has_free(S), stutter = 1.

% roots: the current states and the results of acting in them
root(S) :- current(S).
root(T) :- current(S), result(_,S,T).

% fut(R,K,X): X is in F^K(R)
fut(R,0,R) :- root(R).
fut(R,K+1,T) :- fut(R,K,X), succ(X,T), K < horizon.
nonempty(R,K) :- fut(R,K,_).

lookahead(1..horizon).
undes(X,den-D) :- des(X,D).

%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%
%%% Benefit
%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%

applicable(A,S) :- result(A,S,_).

% Bnf(A,X) = Bnf(A,X,0) for the states X of the futures of current states
need(X) :- current(S), fut(S,_,X).
bnf0(A,X,V) :- need(X), applicable(A,X), V = #min{ D,T : result(A,X,T), des(T,D) }.
bnf0(A,X,inapplicable) :- need(X), action(A), not applicable(A,X).

% Bnf(A,S,K) for current S and 1 <= K <= horizon
res_future(A,S,K) :- current(S), result(A,S,T), nonempty(T,K), lookahead(K).
bnfk(A,S,K,V) :- res_future(A,S,K), V = #min{ D,Y : result(A,S,T), fut(T,K,Y), des(Y,D) }.
bnfk(A,S,K,inf_empty) :- current(S), applicable(A,S), lookahead(K), not res_future(A,S,K).
bnfk(A,S,K,inapplicable) :- current(S), action(A), lookahead(K), not applicable(A,S).

%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%
%%% Aggregates over F^k(s) (empty futures take sup_empty / inf_empty)
%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%

cur_k(S,K) :- current(S), lookahead(K).
m(A,X,(B+U-|B-U|)/2) :- bnf0(A,X,B), undes(X,U).      % min(1 - Des(x), Bnf(a,x))

max_u(S,K,V) :- cur_k(S,K), nonempty(S,K), V = #max{ U,X : fut(S,K,X), undes(X,U) }.
min_u(S,K,V) :- cur_k(S,K), nonempty(S,K), V = #min{ U,X : fut(S,K,X), undes(X,U) }.
max_b(A,S,K,V) :- cur_k(S,K), action(A), nonempty(S,K), V = #max{ B,X : fut(S,K,X), bnf0(A,X,B) }.
min_b(A,S,K,V) :- cur_k(S,K), action(A), nonempty(S,K), V = #min{ B,X : fut(S,K,X), bnf0(A,X,B) }.
max_m(A,S,K,V) :- cur_k(S,K), action(A), nonempty(S,K), V = #max{ M,X : fut(S,K,X), m(A,X,M) }.
min_m(A,S,K,V) :- cur_k(S,K), action(A), nonempty(S,K), V = #min{ M,X : fut(S,K,X), m(A,X,M) }.

max_u(S,K,sup_empty) :- cur_k(S,K), not nonempty(S,K).
min_u(S,K,inf_empty) :- cur_k(S,K), not nonempty(S,K).
max_b(A,S,K,sup_empty) :- cur_k(S,K), action(A), not nonempty(S,K).
min_b(A,S,K,inf_empty) :- cur_k(S,K), action(A), not nonempty(S,K).
max_m(A,S,K,sup_empty) :- cur_k(S,K), action(A), not nonempty(S,K).
min_m(A,S,K,inf_empty) :- cur_k(S,K), action(A), not nonempty(S,K).

%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%
%%% Opportunities, equilibrium, argmax
%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%%

now(S,U) :- current(S), undes(S,U).

opp(0,A,S,0,(B+U-|B-U|)/2,B) :- now(S,U), bnf0(A,S,B).
opp(1,A,S,K,(B+U-|B-U|)/2,B) :- now(S,U), max_b(A,S,K,B).
opp(2,A,S,K,(B+U-|B-U|)/2,B) :- now(S,U), min_b(A,S,K,B).
opp(3,A,S,K,M,B) :- max_m(A,S,K,M), max_b(A,S,K,B).
opp(4,A,S,K,M,B) :- min_m(A,S,K,M), min_b(A,S,K,B).
opp(5,A,S,K,(B+V-|B-V|)/2,B) :- max_u(S,K,V), bnfk(A,S,K,B).
opp(6,A,S,K,(B+V-|B-V|)/2,B) :- min_u(S,K,V), bnfk(A,S,K,B).

top(S,M) :- current(S), M = #max{ 0; D,I,A,K : opp(I,A,S,K,D,_) }.
eq(S,den-M) :- top(S,M).
argmax(S,I,A,K) :- opp(I,A,S,K,D,_), top(S,D), D > 0.

#show opp/6.
#show eq/2.
#show argmax/4.
