// Regressions of rolls on two spheres on small circles, each the real neighbourhood of a turn
// that went wrong in a shaking run (docs/shaking.md, "Invariants"). Both came from starting the
// roll on the circle of points at exactly σ from the two spheres, up to ~σ/ρ tolerances away from
// the sphere's centre: the path now starts at the centre itself.
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "arches/core/CellList.h"
#include "arches/generator/DropAndRoll.h"
#include "arches/generator/Packing.h"

namespace {

using arches::Vec3;

struct TurnOutcome {
  double closest = 10;  // nearest neighbour after the turn (σ = 1)
  arches::generator::TurnResult result;
  std::vector<double> support_distances;  // one per supporting sphere
  std::vector<double> distance_to;        // to every neighbour, by index, after the turn
};

// One drop-and-roll turn of `mover` among fixed `neighbours` (6σ box, the shaking stage's
// options, budget δ = 0.5σ as in the presets).
TurnOutcome replayTurn(const std::vector<Vec3>& neighbours, const Vec3& mover) {
  arches::generator::Packing packing(arches::PeriodicBox{6.0, 6.0}, 1.0, 1);
  for (const Vec3& q : neighbours) packing.addBase(q);
  const int id = 0;
  packing.setPosition(id, mover);
  arches::CellList cells(packing.box(), packing.sigma());
  for (std::size_t j = 0; j < neighbours.size(); ++j)
    cells.insert(packing.baseId(j), packing.position(packing.baseId(j)));
  cells.insert(id, packing.position(id));
  arches::generator::DropAndRollOptions options;
  options.resting_supports = arches::generator::RestingSupports::KeepAsFound;  // as in the shaking stage
  options.contact_tolerance = 1e-9;  // the tolerance of the runs these turns came from
  arches::generator::DropAndRoll engine(packing, cells, options, 1);
  TurnOutcome out;
  out.result = engine.move(id, 0.5);
  for (std::size_t j = 0; j < neighbours.size(); ++j) {
    out.distance_to.push_back(
        packing.box().minimumImage(packing.position(packing.baseId(j)) - packing.position(id)).norm());
    out.closest = std::min(out.closest, out.distance_to.back());
  }
  for (int s : out.result.supports)
    if (s >= 0)
      out.support_distances.push_back(packing.box().minimumImage(packing.position(s) - packing.position(id)).norm());
  return out;
}

TEST(DropAndRollRegression, RollOnASmallCircleDoesNotPassThroughANeighbourAtItsStart) {
  const std::vector<Vec3> neighbours = {{5.645717672632694, 4.140013940670456, 28.06466699505091},
                                        {6.384550208309665, 5.47252496195504, 29.720764252581986},
                                        {5.749906735902322, 6.155884304229772, 28.59288803179974},
                                        {7.048716587193457, 6.525151353560187, 29.066401952308198},
                                        {4.006771782802102, 4.55672761288816, 28.94225091281683},
                                        {7.009785908618168, 4.156520225744781, 27.263638945550433},
                                        {6.246881467750894, 3.560591394412593, 27.514329276620547},
                                        {5.585013056424529, 4.635775439742407, 29.76951539844359},
                                        {6.469435191238115, 4.892507666462456, 27.671491356763983},
                                        {5.988082349728645, 5.334275615138249, 26.914430909049575},
                                        {7.454485367841341, 5.229463861841409, 28.473880090556047},
                                        {5.433783338112637, 4.543680492321653, 27.17464612286331},
                                        {7.344781360168607, 5.385183762669115, 29.45557064423717},
                                        {4.620098730732437, 6.035133304314127, 29.175758299766528},
                                        {4.350944274054112, 5.189210427653853, 29.636160694626724},
                                        {4.622095508447532, 3.9535497667963124, 28.43275810225614},
                                        {6.702729825369502, 4.094188463166088, 28.226703085146728},
                                        {5.085608829278612, 3.36595719356622, 27.769515786584876},
                                        {5.745443540628138, 6.7348836570067725, 29.40820381891964},
                                        {5.84337298158801, 6.714389206589155, 27.348955504856036},
                                        {4.889254859742381, 5.150804912497695, 28.794289724856686},
                                        {6.61023341005804, 5.677282085922285, 28.768324431578442},
                                        {6.2142155273129696, 4.490612609663081, 29.004007194773767},
                                        {5.550404062232106, 5.8152512912852306, 27.674101966553447},
                                        {4.654182918655836, 5.865957805415517, 27.233401942464955},
                                        {3.936911410133923, 5.199524983105584, 28.179406846724536},
                                        {6.5717767818264825, 6.652388871222302, 28.03129256394967},
                                        {6.840302689670915, 4.5842679497063035, 29.778115418739876},
                                        {4.851770149151172, 5.065068845445566, 27.79867723835487},
                                        {5.1157246041761795, 6.6906847324807615, 28.03449612127287},
                                        {5.397328983949919, 5.609292078799491, 29.638977884991164},
                                        {6.662825989322039, 5.847200977147762, 27.445304085351125},
                                        {5.3835055791221595, 3.939238881410173, 29.080870671826215},
                                        {7.353626807551002, 4.351084777417033, 28.941082118443294}};
  const Vec3 mover(5.793099955861697, 5.135969001038184, 28.366687178147444);
  // The paper's phi0.560 run at cycle 5800 (packing id 1618 at the start of its turn), dumped
  // with arches-cycle-check. Sphere 693 (here the one that ends closest) was no contact at the
  // centre but held the circle's start point; the roll went 0.021σ into it.
  const TurnOutcome turn = replayTurn(neighbours, mover);
  EXPECT_GT(turn.closest, 1 - 1e-9);
}

TEST(DropAndRollRegression, RollOnATinyCircleStartsAtTheSphereAndPressesIntoNothing) {
  // Packing id 532 at the start of turn 5987 of cycle 80 of `arches-generator shake --preset
  // phi0.595 --cycles 200 --sample-every 1` (seed 1): of the spheres `arches-cycle-check --dump`
  // printed (within 3σ), those within 2σ (ids of the run in the comments). It touches 533, 535, 541 (gap 9.8e-10σ) and
  // 549, and rolls on 535 and 541, whose normals are 173° apart (circle radius ≈ 0.06σ). Starting on the exact circle
  // put it 4.4e-9σ inside 533 (a touching sphere it was not rolling on); that overlap then passed up a chain of mutual
  // supports and was stored.
  const std::vector<Vec3> neighbours = {
      {2.3651193579978647, 1.888791680704909, 11.701576617197029},   // 445
      {3.3213661125248053, 2.439717092569727, 11.94102103222821},    // 474
      {3.2456793469448915, 3.2754097435853193, 12.484978113765516},  // 485
      {1.7696185718560486, 3.3402032314501993, 11.912982736600402},  // 489
      {1.4231932873022708, 2.4661970175241823, 12.397095424168377},  // 493
      {2.4216129593930393, 2.688096154030883, 12.29984146818068},    // 498
      {2.7054407648633, 3.4505238479334452, 11.578219858350952},     // 501
      {4.23334905454563, 3.512668275121379, 12.151519534618032},     // 502
      {3.8898342865256907, 2.55973317047999, 12.754925250297594},    // 509
      {3.938610779668395, 1.5237401139346392, 12.57842396090627},    // 510
      {3.8294895360663066, 4.123891062924176, 12.83218405771603},    // 519
      {2.324886245204773, 3.5984782166576963, 12.703534343359859},   // 521
      {1.4681836361456588, 3.2528834532940145, 13.086450651666135},  // 524
      {2.046985778080008, 1.7070672501697917, 12.63226224912124},    // 530
      {2.67079824206477, 0.9086379748055837, 12.708533131511684},    // 531
      {3.559065586849084, 3.3060903447963104, 13.434108135720535},   // 533
      {2.5936501764207773, 3.607153861560488, 13.6667013498872},     // 535
      {1.9721814350003914, 4.312794796726788, 13.307977177958044},   // 539
      {3.023757186802213, 1.8988990219048323, 12.727751444613892},   // 541
      {2.4830893056401298, 1.6460447261755047, 13.53008738349709},   // 543
      {1.7636722853482938, 1.698856091046695, 14.223582508238179},   // 545
      {1.7145756829864462, 2.3199787667169938, 13.349090719089668},  // 546
      {2.3035875457634187, 2.625774436402487, 14.114359052665153},   // 549
      {3.6727330046452282, 1.8465932344690899, 13.486760339200455},  // 559
      {4.4007599300964095, 2.685659052628392, 13.605276764764534},   // 562
      {1.4431349370778321, 1.3477970834678976, 13.34380220522979},   // 564
      {3.814006888864428, 3.366836995569191, 14.41677046713597},     // 566
      {3.3016557355060585, 2.5802902612626566, 14.07203791804309},   // 568
      {2.8740081476914336, 4.413650571177149, 12.887814479665005},   // 570
      {3.1998991878085903, 0.9584605480395589, 13.645895806346006},  // 576
      {4.417034562315632, 3.738747297365737, 13.711050726396326},    // 581
      {1.5770277671303055, 2.5352934531034577, 14.795478777628277},  // 592
      {3.0545107347507745, 1.6523732050229614, 14.351124437497415},  // 593
      {2.8800157822268417, 3.692453767987573, 14.715339826508746},   // 602
      {2.346456657189324, 4.394344793015897, 14.231702059164927},    // 604
      {1.9271796964584516, 3.456525809533694, 14.524443540328638},   // 605
      {3.374607706442917, 4.149665933011851, 13.976194465531588},    // 613
      {1.1190824665816825, 2.9860937483348216, 13.984755514581199},  // 630
      {2.3477800784947895, 1.9315993162916825, 15.001174095826478},  // 640
      {3.287693293033028, 2.3262655574318507, 15.0521914755742},     // 641
      {2.4584060065797777, 2.9102984491689585, 15.174118917491088},  // 644
      {4.117580995360017, 2.074872593977493, 14.352785049690548},    // 661
  };
  const Vec3 mover(2.7716344881362995, 2.7224059813390777, 13.235954587593074);
  const TurnOutcome turn = replayTurn(neighbours, mover);
  EXPECT_EQ(turn.result.status, arches::generator::TurnStatus::Stable);
  EXPECT_GT(turn.closest, 1 - 1e-9);
  ASSERT_EQ(turn.support_distances.size(), 3u);
  // The supports touch within the contact tolerance: 498 is the new contact (σ), 535 and 541
  // the spheres rolled on, each at the distance it had at the start (541's gap of 9.8e-10σ kept,
  // not closed: closing it is what moved the sphere into 533).
  for (double d : turn.support_distances) EXPECT_NEAR(d, 1.0, 1e-9);
  const Vec3 s541 = neighbours[18];
  const double before = arches::PeriodicBox{6.0, 6.0}.minimumImage(s541 - mover).norm();
  EXPECT_NEAR(before - 1, 9.7657e-10, 1e-14);
  EXPECT_NEAR(turn.distance_to[18], before, 1e-13);
}

}  // namespace
