import sympy as sp, json, sys
from resistance_series import resist_series, x
eta = sp.Rational(sys.argv[1])
Rp = resist_series((1,2,0,sp.Rational(1,6)),(eta,2*eta,0,eta**3/6),eta, N=5)
d = json.load(open("eta1_first_principles.json"))
for name,(i,j),k in [('X2',(0,0),2),('X4',(0,0),4),('Y1',(0,1),1),('Y3',(0,1),3),('Y5',(0,1),5),('W0',(1,1),0),('W2',(1,1),2),('W4',(1,1),4),('Z0',(2,2),0),('Z2',(2,2),2),('Z4',(2,2),4),('V0',(2,3),0),('V2',(2,3),2),('V4',(2,3),4),('U0',(3,3),0),('U2',(3,3),2),('U4',(3,3),4)]:
    c = sp.Rational(sp.expand(Rp[i,j]).coeff(x,k))
    d[name] = [int(c.p), int(c.q)]
json.dump(d, open(sys.argv[2],'w'))
