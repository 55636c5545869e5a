#!/usr/bin/python3
"""The columns of the table in docs/model.md section 15 from grainflow_homogeneity_probe outputs:
    tools/probe/homogeneity_table.py old.json new.json ...
slope of <v_x>(y) over gammadot, half range of the residual v_x - gammadot (y - Ly/2) [gammadot d]
and its largest deviation from a line over Ly, phi of the tenths of the height (min-max),
sigma_xy/P (mean of the tenths), their largest relative deviation and the error of one tenth
(scatter of the windows / sqrt(windows)), and sum m u_x / M over gammadot; windows after strain 5.
"""
import json, sys, numpy as np
def summ(f, skip=5):
    d = json.load(open(f)); W = [w for w in d['windows'] if w['strain'] > skip]
    R = np.array([w['residual_vx_over_gd'] for w in W]); nb = R.shape[1]; k = nb // 10
    ly = np.mean([w['ly'] for w in W]); yc = (np.arange(nb) + 0.5) / nb * ly
    m = R.mean(0); p = np.polyfit(yc, m, 1)
    dev = np.abs(m - np.polyval(p, yc)).max()
    phi = np.array([w['phi'] for w in W]).mean(0).reshape(10, k).mean(1)
    sxy = np.array([np.array(w['sxy_contact']) + np.array(w['sxy_kinetic']) for w in W]).reshape(len(W), 10, k).mean(2)
    sm = sxy.mean(0); se = sxy.std(0, ddof=1) / np.sqrt(len(W))
    ux = [w['ux_cm_over_gd'] for w in W]
    return dict(f=f, slope=1 + p[0], amp=(m.max() - m.min()) / 2, dev_gdLy=dev / ly, ly=ly, lx=d['lx'],
                phimin=phi.min(), phimax=phi.max(), phimean=phi.mean(),
                sxy=sm.mean(), sxyvar=np.abs(sm - sm.mean()).max() / abs(sm.mean()), sxyerr=se.mean(), ux=np.mean(ux),
                fixed=d.get('fixed_at'))
if __name__ == '__main__':
    print('%-22s %6s %6s %7s %6s %6s %12s %7s %6s %6s %7s' % ('file', 'slope', 'amp', 'dev/Ly', 'Ly', 'Lx', 'phi min-max', 'sxy', 'var', 'err', 'ux_cm'))
    for f in sys.argv[1:]:
        s = summ(f)
        print('%-22s %6.3f %6.2f %7.4f %6.1f %6.1f %5.3f-%5.3f %7.3f %6.3f %6.3f %7.3f' % (f, s['slope'], s['amp'], s['dev_gdLy'], s['ly'], s['lx'], s['phimin'], s['phimax'], s['sxy'], s['sxyvar'], s['sxyerr'], s['ux']), s['fixed'] or '')
