// The settings panel's values (web/src/client/gui-model.ts): the paper's
// defaults, the JSON that goes into a run, the URL and localStorage round trips.
import { describe, expect, it } from 'vitest';
import {
  breedingShares,
  copySettings,
  evolveExtras,
  isPaper,
  PAPER,
  queryParams,
  RANGE_CAPS,
  RANGE_KEYS,
  settingsFromQuery,
  settingsFromStored,
  storedText,
  swimFlags,
  trainExtras,
  water,
} from '../../web/src/client/gui-model';

describe('the settings panel model', () => {
  it('starts at the paper’s values: Table 1, section 8, equation 11', () => {
    expect(PAPER.ranges.body_parts).toEqual([3, 10]);
    expect(PAPER.ranges.length).toEqual([0.2, 1]);
    expect(PAPER.ranges.radius).toEqual([0.1, 0.4]);
    expect(PAPER.ranges.cycle_duration).toEqual([0.3, 1.2]);
    expect(PAPER.ranges.control_points).toEqual([2, 6]);
    expect([PAPER.elite_fraction, PAPER.copy_rate, PAPER.crossover_rate, PAPER.graft_rate, PAPER.random_rate, PAPER.fitter_probability]).toEqual([
      0.2, 0.3, 0.3, 0.3, 0.1, 0.9,
    ]);
    expect([PAPER.k1, PAPER.k2, PAPER.k3]).toEqual([0.1, 2, 1]);
    expect(PAPER.drag_form).toBe('consistent');
    expect(isPaper(PAPER)).toBe(true);
    // Each default range lies within its hard cap.
    for (const k of RANGE_KEYS) {
      const [lo, hi] = PAPER.ranges[k];
      const [a, b] = RANGE_CAPS[k].cap;
      expect(lo >= a && hi <= b && lo <= hi, k).toBe(true);
    }
  });

  it('sends, with the paper’s values, exactly the JSON it always has (the runs compare bit for bit)', () => {
    // The values come from the generated shared/core-types.ts; the text, key order included, is the wire format.
    expect(JSON.stringify(evolveExtras(PAPER))).toBe(
      '{"elite_fraction":0.2,"copy_rate":0.3,"crossover_rate":0.3,"graft_rate":0.3,"random_rate":0.1,"fitter_probability":0.9,' +
        '"mutation":{"parameters_per_genotype":2,"step":0.1,"add_node":0.05,"drop_node":0.05,"add_edge":0.05,"drop_edge":0.05,"recursion":0.05,"dof_count":0.05,"point_count":0.05},' +
        '"ranges":{"body_parts":[3,10],"length":[0.2,1],"radius":[0.1,0.4],"theta":[0,3.1415927],"phi":[0,3.1415927],"delta":[0,3.1415927],"cycle_duration":[0.3,1.2],"control_points":[2,6],"dofs":[1,3],"scale":[0.5,2]},' +
        '"drag_form":"consistent","physics":{"integrator":"adaptive","muscle":{"stress":300000,"time_constant":0.04}},"heading_window":5}',
    );
    expect(JSON.stringify(trainExtras(PAPER))).toBe(
      '{"k1":0.1,"k2":2,"k3":1,"drag_form":"consistent","physics":{"integrator":"adaptive","muscle":{"stress":300000,"time_constant":0.04}}}',
    );
  });

  it('sends the core’s field names, and copies rather than shares', () => {
    const s = copySettings(PAPER);
    s.ranges.radius[1] = 0.2;
    expect(PAPER.ranges.radius).toEqual([0.1, 0.4]);
    const e = evolveExtras(s);
    expect(Object.keys(e).sort()).toEqual(['copy_rate', 'crossover_rate', 'drag_form', 'elite_fraction', 'fitter_probability', 'graft_rate', 'heading_window', 'mutation', 'physics', 'random_rate', 'ranges'].sort());
    expect(e.physics).toEqual({ integrator: 'adaptive', muscle: { stress: 300000, time_constant: 0.04 } });
    expect(e.ranges.radius).toEqual([0.1, 0.2]);
    expect(e.mutation.step).toBe(0.1);
    expect(trainExtras({ ...s, k2: 5, drag_form: 'printed', physics: 'paper' })).toEqual({
      k1: 0.1,
      k2: 5,
      k3: 1,
      drag_form: 'printed',
      physics: { integrator: 'paper', muscle: { stress: 300000, time_constant: 0.04 } },
    });
  });

  it('carries the physics into the URL, the water of the creature shown and the check command', () => {
    const s = copySettings(PAPER);
    expect(swimFlags(s)).toBe('');
    expect(JSON.parse(water(s).physics)).toEqual({ integrator: 'adaptive', muscle: { stress: 300000, time_constant: 0.04 } });
    s.physics = 'paper';
    s.muscle_time = 0.02;
    s.heading_window = 0;
    expect(queryParams(s)).toEqual({ physics: 'paper', muscle_time: '0.02', heading_window: '0' });
    expect(settingsFromQuery('?physics=paper&muscle_time=0.02&heading_window=0').settings).toEqual(s);
    expect(swimFlags(s)).toBe(' --physics paper --muscle-time 0.02 --heading-window 0');
    expect(water(s).heading).toBe(0);
    expect(settingsFromQuery('?physics=quick').errors).toEqual(['URL physics: "quick" is neither adaptive nor paper']);
    expect(settingsFromStored(storedText(s))).toEqual(s);
  });

  it('shows the breeding rates as the shares the core draws them with', () => {
    const paper = breedingShares(PAPER);
    expect(paper?.copy_rate).toBeCloseTo(0.3, 12);
    expect(paper?.graft_rate).toBeCloseTo(0.3, 12);
    expect(paper?.random_rate).toBeCloseTo(0.1, 12);
    const doubled = { ...copySettings(PAPER), copy_rate: 0.6, crossover_rate: 0.6, graft_rate: 0.6, random_rate: 0.2 };
    const shares = breedingShares(doubled);
    expect(shares?.copy_rate).toBeCloseTo(0.3, 12);
    expect(shares?.random_rate).toBeCloseTo(0.1, 12);
    expect(breedingShares({ ...doubled, copy_rate: 0, crossover_rate: 0, graft_rate: 0, random_rate: 0 })).toBeNull();
  });

  it('writes only what differs from the paper into the URL, and reads it back', () => {
    expect(queryParams(PAPER)).toEqual({});
    const s = copySettings(PAPER);
    s.k1 = 0.5;
    s.mutation.step = 0.25;
    s.ranges.radius = [0.15, 0.3];
    s.drag_form = 'printed';
    const q = queryParams(s);
    expect(q).toEqual({ k1: '0.5', 'mutation.step': '0.25', 'ranges.radius': '0.15,0.3', drag_form: 'printed' });
    const back = settingsFromQuery(`?${new URLSearchParams(q).toString()}`);
    expect(back.errors).toEqual([]);
    expect(back.settings).toEqual(s);
    expect(isPaper(back.settings)).toBe(false);
  });

  it('reports bad URL values in one line each and leaves them out', () => {
    const r = settingsFromQuery('?elite_fraction=lots&ranges.length=0.3&drag_form=wet&k3=2&mutation.add_node=');
    expect(r.settings.elite_fraction).toBe(0.2);
    expect(r.settings.ranges.length).toEqual([0.2, 1]);
    expect(r.settings.drag_form).toBe('consistent');
    expect(r.settings.k3).toBe(2);
    expect(r.settings.mutation.add_node).toBe(0.05);
    expect(r.errors).toEqual([
      'URL elite_fraction: "lots" is not a number',
      'URL mutation.add_node: "" is not a number',
      'URL ranges.length: "0.3" is not two numbers MIN,MAX',
      'URL drag_form: "wet" is neither consistent nor printed',
    ]);
    // Whether values make sense together is the core's to say: passed on as given.
    expect(settingsFromQuery('?ranges.radius=0.3,0.2').settings.ranges.radius).toEqual([0.3, 0.2]);
  });

  it('keeps the values in storage, and reads damaged or old storage as the paper’s', () => {
    const s = copySettings(PAPER);
    s.graft_rate = 0.7;
    s.ranges.dofs = [1, 2];
    expect(settingsFromStored(storedText(s))).toEqual(s);
    expect(settingsFromStored(null)).toEqual(PAPER);
    expect(settingsFromStored('{not json')).toEqual(PAPER);
    expect(settingsFromStored(JSON.stringify({ version: 99, settings: s }))).toEqual(PAPER);
    // Field by field: a bad one falls back, the good ones stay.
    const mixed = settingsFromStored(JSON.stringify({ version: 1, settings: { k2: 4, k3: 'x', ranges: { radius: [0.2], length: [0.3, 0.5] }, drag_form: 'wet' } }));
    expect(mixed.k2).toBe(4);
    expect(mixed.k3).toBe(1);
    expect(mixed.ranges.radius).toEqual([0.1, 0.4]);
    expect(mixed.ranges.length).toEqual([0.3, 0.5]);
    expect(mixed.drag_form).toBe('consistent');
  });
});
