// Regression: a roll on two spheres on a small circle passed through a neighbour that was no
// contact at the sphere's centre but held the circle's start point (docs/shaking.md, "Known
// problems left alone"). The neighbourhood is the real one, dumped with arches-cycle-check from
// the paper's phi0.560 run at cycle 5800 (the mover is packing id 1618 at the start of its turn).
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "arches/generator/CellList.h"
#include "arches/generator/DropAndRoll.h"
#include "arches/generator/Packing.h"

namespace {

using arches::generator::Vec3;

TEST(DropAndRollRegression, RollOnASmallCircleDoesNotPassThroughANeighbourAtItsStart) {
  const std::vector<Vec3> neighbours = {
      {5.645717672632694, 4.140013940670456, 28.06466699505091},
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
  arches::generator::Packing packing(arches::generator::Box{6.0, 6.0}, 1.0);
  for (const Vec3& q : neighbours) packing.addBase(q);
  const int id = packing.addMobile(mover);
  arches::generator::CellList cells(packing.box(), packing.sigma());
  for (std::size_t i = 0; i < packing.size(); ++i) cells.insert(static_cast<int>(i), packing.position(static_cast<int>(i)));
  arches::generator::DropAndRollOptions options;
  options.snap_resting_supports = false;  // as in the shaking stage
  arches::generator::DropAndRoll engine(packing, cells, options, 1);
  // The turn of the run: budget δ = 0.5σ; before the fix it ended 0.021σ inside a neighbour.
  engine.move(id, 0.5);
  double closest = 10;
  for (int j = 0; j < id; ++j)
    closest = std::min(closest, packing.minimumImage(packing.position(j) - packing.position(id)).norm());
  EXPECT_GT(closest, 1 - 1e-9);
}

}  // namespace
