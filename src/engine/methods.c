/* methods.c - the integration methods chaoslab knows, as data: ARKODE's built-in explicit
 * tables by their SUNDIALS names, custom Butcher tables (forward Euler, Heun, classical RK4,
 * DOP853, Prince-Dormand 8(7), Verner 9(8)), ARKODE's symplectic partitioned tables (SPRKStep),
 * CVODE's Adams and BDF, and GSL's odeiv2 steppers, each with its engine, the engine's own id
 * (variant) and its capabilities (cl_method_can); and the step controllers of ARKODE's ERK.
 *
 * Names: a row's name is its library's (SUNDIALS' ID, GSL's gsl_ name) or, for chaoslab's own
 * tables, a short plain one. Where one method exists twice, from two tables or on two engines, the
 * names say which: the plain name is chaoslab's table on ERKStep (vern98, pd87, heun, euler), an
 * arkode_ alias ARKODE's built-in table (arkode_verner98, arkode_heun_euler, arkode_euler),
 * a gsl_ name GSL's stepper (gsl_rk8pd). The names these had before (verner98, heun_euler,
 * forward_euler, rk8pd) stay accepted as each row's former name, so a scene naming them runs the
 * same method; the result file's method and method_alias attributes hold the row's name and its
 * current alias, the resolved configuration what the scene wrote. */
#include "engine/engine.h"
#include "engine/methods.h"

#include <arkode/arkode_butcher_erk.h>
#include <arkode/arkode_sprk.h>
#include <cvode/cvode.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sunadaptcontroller/sunadaptcontroller_imexgus.h>
#include <sunadaptcontroller/sunadaptcontroller_soderlind.h>
#include <sundials/sundials_config.h>

/* Forward Euler. */
static const double euler_c[] = {0.0};
static const double euler_A[] = {0.0};
static const double euler_b[] = {1.0};
static const struct cl_tableau euler = {1, 1, 0, euler_c, euler_A, euler_b, NULL};

/* Heun's method, the thesis's RK2 (trapezoidal weights). */
static const double heun_c[] = {0.0, 1.0};
static const double heun_A[] = {0.0, 0.0, 1.0, 0.0};
static const double heun_b[] = {0.5, 0.5};
static const struct cl_tableau heun = {2, 2, 0, heun_c, heun_A, heun_b, NULL};

/* Classical Runge-Kutta, order 4 (Kutta 1901). */
static const double rk4_c[] = {0.0, 0.5, 0.5, 1.0};
static const double rk4_A[] = {0, 0, 0, 0, 0.5, 0, 0, 0, 0, 0.5, 0, 0, 0, 0, 1.0, 0};
static const double rk4_b[] = {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6};
static const struct cl_tableau rk4 = {4, 4, 0, rk4_c, rk4_A, rk4_b, NULL};

/* DOP853: Dormand-Prince order 8 with Hairer's coefficients (Hairer, Norsett, Wanner, Solving
 * ODEs I, 2nd ed., §II.10; dop853.f). 12 stages; embedding d = b - E5 of order 5. Hairer's code
 * combines the 5th- and 3rd-order estimates as err5^2 / sqrt(err5^2 + 0.01 err3^2); ARKODE takes
 * one embedding and treats it as order p = 5, so its controller sees a pessimistic estimate and
 * takes more, smaller steps than dop853.f at the same tolerance (docs/accuracy.md, "DOP853's single embedding": ~3.6x an
 * 8(7) pair), and the solution is more accurate than the tolerance asks. */
#define DOP853_S 12
static const double dop853_c[DOP853_S] = {
    0.0,
    0.526001519587677318785587544488e-01,
    0.789002279381515978178381316732e-01,
    0.118350341907227396726757197510,
    0.281649658092772603273242802490,
    0.333333333333333333333333333333,
    0.25,
    0.307692307692307692307692307692,
    0.651282051282051282051282051282,
    0.6,
    0.857142857142857142857142857142,
    1.0,
};
static const double dop853_A[DOP853_S * DOP853_S] = {
    [1 * 12 + 0] = 5.26001519587677318785587544488e-2,
    [2 * 12 + 0] = 1.97250569845378994544595329183e-2,
    [2 * 12 + 1] = 5.91751709536136983633785987549e-2,
    [3 * 12 + 0] = 2.95875854768068491816892993775e-2,
    [3 * 12 + 2] = 8.87627564304205475450678981324e-2,
    [4 * 12 + 0] = 2.41365134159266685502369798665e-1,
    [4 * 12 + 2] = -8.84549479328286085344864962717e-1,
    [4 * 12 + 3] = 9.24834003261792003115737966543e-1,
    [5 * 12 + 0] = 3.7037037037037037037037037037e-2,
    [5 * 12 + 3] = 1.70828608729473871279604482173e-1,
    [5 * 12 + 4] = 1.25467687566822425016691814123e-1,
    [6 * 12 + 0] = 3.7109375e-2,
    [6 * 12 + 3] = 1.70252211019544039314978060272e-1,
    [6 * 12 + 4] = 6.02165389804559606850219397283e-2,
    [6 * 12 + 5] = -1.7578125e-2,
    [7 * 12 + 0] = 3.70920001185047927108779319836e-2,
    [7 * 12 + 3] = 1.70383925712239993810214054705e-1,
    [7 * 12 + 4] = 1.07262030446373284651809199168e-1,
    [7 * 12 + 5] = -1.53194377486244017527936158236e-2,
    [7 * 12 + 6] = 8.27378916381402288758473766002e-3,
    [8 * 12 + 0] = 6.24110958716075717114429577812e-1,
    [8 * 12 + 3] = -3.36089262944694129406857109825,
    [8 * 12 + 4] = -8.68219346841726006818189891453e-1,
    [8 * 12 + 5] = 2.75920996994467083049415600797e1,
    [8 * 12 + 6] = 2.01540675504778934086186788979e1,
    [8 * 12 + 7] = -4.34898841810699588477366255144e1,
    [9 * 12 + 0] = 4.77662536438264365890433908527e-1,
    [9 * 12 + 3] = -2.48811461997166764192642586468,
    [9 * 12 + 4] = -5.90290826836842996371446475743e-1,
    [9 * 12 + 5] = 2.12300514481811942347288949897e1,
    [9 * 12 + 6] = 1.52792336328824235832596922938e1,
    [9 * 12 + 7] = -3.32882109689848629194453265587e1,
    [9 * 12 + 8] = -2.03312017085086261358222928593e-2,
    [10 * 12 + 0] = -9.3714243008598732571704021658e-1,
    [10 * 12 + 3] = 5.18637242884406370830023853209,
    [10 * 12 + 4] = 1.09143734899672957818500254654,
    [10 * 12 + 5] = -8.14978701074692612513997267357,
    [10 * 12 + 6] = -1.85200656599969598641566180701e1,
    [10 * 12 + 7] = 2.27394870993505042818970056734e1,
    [10 * 12 + 8] = 2.49360555267965238987089396762,
    [10 * 12 + 9] = -3.0467644718982195003823669022,
    [11 * 12 + 0] = 2.27331014751653820792359768449,
    [11 * 12 + 3] = -1.05344954667372501984066689879e1,
    [11 * 12 + 4] = -2.00087205822486249909675718444,
    [11 * 12 + 5] = -1.79589318631187989172765950534e1,
    [11 * 12 + 6] = 2.79488845294199600508499808837e1,
    [11 * 12 + 7] = -2.85899827713502369474065508674,
    [11 * 12 + 8] = -8.87285693353062954433549289258,
    [11 * 12 + 9] = 1.23605671757943030647266201528e1,
    [11 * 12 + 10] = 6.43392746015763530355970484046e-1,
};
static const double dop853_b[DOP853_S] = {
    5.42937341165687622380535766363e-2, 0, 0, 0, 0,
    4.45031289275240888144113950566, 1.89151789931450038304281599044,
    -5.8012039600105847814672114227, 3.1116436695781989440891606237e-1,
    -1.52160949662516078556178806805e-1, 2.01365400804030348374776537501e-1,
    4.47106157277725905176885569043e-2,
};
/* d = b - E5 (Hairer's E5 = b - b_hat5). */
static const double dop853_d[DOP853_S] = {
    5.42937341165687622380535766363e-2 - 0.1312004499419488073250102996e-1, 0, 0, 0, 0,
    4.45031289275240888144113950566 + 0.1225156446376204440720569753e1,
    1.89151789931450038304281599044 + 0.4957589496572501915214079952,
    -5.8012039600105847814672114227 - 0.1664377182454986536961530415e1,
    3.1116436695781989440891606237e-1 + 0.3503288487499736816886487290,
    -1.52160949662516078556178806805e-1 - 0.3341791187130174790297318841,
    2.01365400804030348374776537501e-1 - 0.8192320648511571246570742613e-1,
    4.47106157277725905176885569043e-2 + 0.2235530786388629525884427845e-1,
};
static const struct cl_tableau dop853 = {DOP853_S, 8, 5, dop853_c, dop853_A, dop853_b, dop853_d};


/* Prince-Dormand 8(7), 13 stages (P. J. Prince, J. R. Dormand, J. Comput. Appl. Math. 7 (1981)
 * 67-75; the coefficients GSL's rk8pd uses): order 8 with a 7th-order embedding, so ARKODE's
 * single-embedding controller sees an estimate of the right order (unlike DOP853's 5th). */
#define PD87_S 13
static const double pd87_c[PD87_S] = {
    0.0, 1.0 / 18.0, 1.0 / 12.0, 1.0 / 8.0, 5.0 / 16.0, 3.0 / 8.0, 59.0 / 400.0, 93.0 / 200.0,
    5490023248.0 / 9719169821.0, 13.0 / 20.0, 1201146811.0 / 1299019798.0, 1.0, 1.0,
};
static const double pd87_A[PD87_S * PD87_S] = {
    [1 * 13 + 0] = 1.0 / 18.0,
    [2 * 13 + 0] = 1.0 / 48.0, [2 * 13 + 1] = 1.0 / 16.0,
    [3 * 13 + 0] = 1.0 / 32.0, [3 * 13 + 2] = 3.0 / 32.0,
    [4 * 13 + 0] = 5.0 / 16.0, [4 * 13 + 2] = -75.0 / 64.0, [4 * 13 + 3] = 75.0 / 64.0,
    [5 * 13 + 0] = 3.0 / 80.0, [5 * 13 + 3] = 3.0 / 16.0, [5 * 13 + 4] = 3.0 / 20.0,
    [6 * 13 + 0] = 29443841.0 / 614563906.0, [6 * 13 + 3] = 77736538.0 / 692538347.0,
    [6 * 13 + 4] = -28693883.0 / 1125000000.0, [6 * 13 + 5] = 23124283.0 / 1800000000.0,
    [7 * 13 + 0] = 16016141.0 / 946692911.0, [7 * 13 + 3] = 61564180.0 / 158732637.0,
    [7 * 13 + 4] = 22789713.0 / 633445777.0, [7 * 13 + 5] = 545815736.0 / 2771057229.0,
    [7 * 13 + 6] = -180193667.0 / 1043307555.0,
    [8 * 13 + 0] = 39632708.0 / 573591083.0, [8 * 13 + 3] = -433636366.0 / 683701615.0,
    [8 * 13 + 4] = -421739975.0 / 2616292301.0, [8 * 13 + 5] = 100302831.0 / 723423059.0,
    [8 * 13 + 6] = 790204164.0 / 839813087.0, [8 * 13 + 7] = 800635310.0 / 3783071287.0,
    [9 * 13 + 0] = 246121993.0 / 1340847787.0, [9 * 13 + 3] = -37695042795.0 / 15268766246.0,
    [9 * 13 + 4] = -309121744.0 / 1061227803.0, [9 * 13 + 5] = -12992083.0 / 490766935.0,
    [9 * 13 + 6] = 6005943493.0 / 2108947869.0, [9 * 13 + 7] = 393006217.0 / 1396673457.0,
    [9 * 13 + 8] = 123872331.0 / 1001029789.0,
    [10 * 13 + 0] = -1028468189.0 / 846180014.0, [10 * 13 + 3] = 8478235783.0 / 508512852.0,
    [10 * 13 + 4] = 1311729495.0 / 1432422823.0, [10 * 13 + 5] = -10304129995.0 / 1701304382.0,
    [10 * 13 + 6] = -48777925059.0 / 3047939560.0, [10 * 13 + 7] = 15336726248.0 / 1032824649.0,
    [10 * 13 + 8] = -45442868181.0 / 3398467696.0, [10 * 13 + 9] = 3065993473.0 / 597172653.0,
    [11 * 13 + 0] = 185892177.0 / 718116043.0, [11 * 13 + 3] = -3185094517.0 / 667107341.0,
    [11 * 13 + 4] = -477755414.0 / 1098053517.0, [11 * 13 + 5] = -703635378.0 / 230739211.0,
    [11 * 13 + 6] = 5731566787.0 / 1027545527.0, [11 * 13 + 7] = 5232866602.0 / 850066563.0,
    [11 * 13 + 8] = -4093664535.0 / 808688257.0, [11 * 13 + 9] = 3962137247.0 / 1805957418.0,
    [11 * 13 + 10] = 65686358.0 / 487910083.0,
    [12 * 13 + 0] = 403863854.0 / 491063109.0, [12 * 13 + 3] = -5068492393.0 / 434740067.0,
    [12 * 13 + 4] = -411421997.0 / 543043805.0, [12 * 13 + 5] = 652783627.0 / 914296604.0,
    [12 * 13 + 6] = 11173962825.0 / 925320556.0, [12 * 13 + 7] = -13158990841.0 / 6184727034.0,
    [12 * 13 + 8] = 3936647629.0 / 1978049680.0, [12 * 13 + 9] = -160528059.0 / 685178525.0,
    [12 * 13 + 10] = 248638103.0 / 1413531060.0,
};
static const double pd87_b[PD87_S] = {
    14005451.0 / 335480064.0, 0, 0, 0, 0, -59238493.0 / 1068277825.0, 181606767.0 / 758867731.0,
    561292985.0 / 797845732.0, -1041891430.0 / 1371343529.0, 760417239.0 / 1151165299.0,
    118820643.0 / 751138087.0, -528747749.0 / 2220607170.0, 1.0 / 4.0,
};
static const double pd87_d[PD87_S] = {
    13451932.0 / 455176623.0, 0, 0, 0, 0, -808719846.0 / 976000145.0, 1757004468.0 / 5645159321.0,
    656045339.0 / 265891186.0, -3867574721.0 / 1518517206.0, 465885868.0 / 322736535.0,
    53011238.0 / 667516719.0, 2.0 / 45.0, 0.0,
};
static const struct cl_tableau pd87 = {PD87_S, 8, 7, pd87_c, pd87_A, pd87_b, pd87_d};

/* Verner's "most efficient" 9(8) pair, 16 stages (J. H. Verner, Numer. Algorithms 53 (2010)
 * 383-396; coefficients RKV98.IIa.Efficient from his published tables, to 40 digits, rounded to
 * double here): order 9 with an 8th-order embedding. Stages 15 and 16 sit at c = 1; b16 = 0, so
 * the pair is not FSAL (16 RHS per step). test_integrators checks the order conditions up to order 9. */
#define VERN98_S 16
static const double vern98_c[VERN98_S] = {
    0.0, 0.03462, 0.09702435063878044594828361677100617517633,
    0.1455365259581706689224254251565092627645, 0.561, 0.2290079115904850126662751771814700052182,
    0.5449920884095149873337248228185299947818, 0.645, 0.48375, 0.06757, 0.25,
    0.6590650618730998549405331618649220295334, 0.8206, 0.9012, 1.0, 1.0,
};
#define V9(i, j) [((i) - 1) * VERN98_S + (j) - 1]
static const double vern98_A[VERN98_S * VERN98_S] = {
    V9(2, 1) = 0.03462,
    V9(3, 1) = -0.0389335438857287327017042687229284478532,
    V9(3, 2) = 0.1359578945245091786499878854939346230295,
    V9(4, 1) = 0.03638413148954266723060635628912731569111,
    V9(4, 3) = 0.1091523944686280016918190688673819470733,
    V9(5, 1) = 2.025763914393969636805657604282571047511,
    V9(5, 3) = -7.638023836496292020387602153091964592952,
    V9(5, 4) = 6.173259922102322383581944548809393545442,
    V9(6, 1) = 0.05112275589406060872792270881648288397197,
    V9(6, 4) = 0.1770823794555021537929910813839068684087,
    V9(6, 5) = 0.00080277624092225014536138698108025283759,
    V9(7, 1) = 0.1316006357975216279279871693164256985334,
    V9(7, 4) = -0.2957276252669636417685183174672273730699,
    V9(7, 5) = 0.0878137803564295237421124704053886667082,
    V9(7, 6) = 0.6213052975225274774321435005639430026100,
    V9(8, 1) = 0.07166666666666666666666666666666666666667,
    V9(8, 6) = 0.3305533578915319409260346730051472207728,
    V9(8, 7) = 0.2427799754418013924072986603281861125606,
    V9(9, 1) = 0.071806640625,
    V9(9, 6) = 0.3294380283228177160744825466257672816401,
    V9(9, 7) = 0.1165190029271822839255174533742327183599,
    V9(9, 8) = -0.034013671875,
    V9(10, 1) = 0.04836757646340646986611287718844085773549,
    V9(10, 6) = 0.03928989925676163974333190042057047002852,
    V9(10, 7) = 0.1054740945890344608263649267140088017604,
    V9(10, 8) = -0.02143865284648312665982642293830533996214,
    V9(10, 9) = -0.1041229174627194437759832813847147895623,
    V9(11, 1) = -0.02664561487201478635337289243849737340534,
    V9(11, 6) = 0.03333333333333333333333333333333333333333,
    V9(11, 7) = -0.1631072244872467239162704487554706387141,
    V9(11, 8) = 0.03396081684127761199487954930015522928244,
    V9(11, 9) = 0.1572319413814626097110769806810024118077,
    V9(11, 10) = 0.2152267478031879552303534778794770376960,
    V9(12, 1) = 0.03689009248708622334786359863227633989718,
    V9(12, 6) = -0.1465181576725542928653609891758501156785,
    V9(12, 7) = 0.2242577768172024345345469822625833796001,
    V9(12, 8) = 0.02294405717066072637090897902753790803034,
    V9(12, 9) = -0.0035850052905728761357394424889330334334,
    V9(12, 10) = 0.08669223316444385506869203619044453906053,
    V9(12, 11) = 0.4383840651968337846196219974168630120572,
    V9(13, 1) = -0.4866012215113340846662212357570395295088,
    V9(13, 6) = -6.304602650282852990657772792012007122988,
    V9(13, 7) = -0.281245618289472564778284183790118418111,
    V9(13, 8) = -2.679019236219849057687906597489223155566,
    V9(13, 9) = 0.518815663924157511565311164615012522024,
    V9(13, 10) = 1.365353187603341710683633635235238678626,
    V9(13, 11) = 5.885091088503946585721274891680604830712,
    V9(13, 12) = 2.802808786272062889819965117517532194812,
    V9(14, 1) = 0.4185367457753471441471025246471931649633,
    V9(14, 6) = 6.724547581906459363100870806514855026676,
    V9(14, 7) = -0.425444280164611790606983409697113064616,
    V9(14, 8) = 3.343279153001265577811816947557982637749,
    V9(14, 9) = 0.617081663117537759528421117507709784737,
    V9(14, 10) = -0.929966123939932833937749523988800852013,
    V9(14, 11) = -6.099948804751010722472962837945508844846,
    V9(14, 12) = -3.002206187889399044804158084895173690015,
    V9(14, 13) = 0.2553202529443445472336424602988558373637,
    V9(15, 1) = -0.779374086122884664644623040843840506343,
    V9(15, 6) = -13.93734253810777678786523664804936051203,
    V9(15, 7) = 1.252048853379357320949735183924200895136,
    V9(15, 8) = -14.69150040801686878191527989293072091588,
    V9(15, 9) = -0.494705058533141685655191992136962873577,
    V9(15, 10) = 2.242974909146236657906984549543692874755,
    V9(15, 11) = 13.36789380382864375813864978592679139881,
    V9(15, 12) = 14.39665048665068644512236935340272139005,
    V9(15, 13) = -0.7975813331776800379127866056663258667437,
    V9(15, 14) = 0.4409353709534277758753793068298041158235,
    V9(16, 1) = 2.058051337466886442151242368989994043993,
    V9(16, 6) = 22.35793772796803295519317565842520212899,
    V9(16, 7) = 0.90949810997556332745009198137971890783,
    V9(16, 8) = 35.89110098240264104710550686568482456493,
    V9(16, 9) = -3.442515027624453437985000403608480262211,
    V9(16, 10) = -4.865481358036368826566013387928704014496,
    V9(16, 11) = -18.90980381354342625688427480879773032857,
    V9(16, 12) = -34.26354448030451782929251177395134170515,
    V9(16, 13) = 1.264756521695642578827783499806516664686,
};
#undef V9
static const double vern98_b[VERN98_S] = {
    0.01461197685842315252051541915018784713459, 0, 0, 0, 0, 0, 0,
    -0.3915211862331339089410228267288242030810, 0.2310932500289506415909675644868993669908,
    0.1274766769992852382560589467488989175618, 0.2246434176204157731566981937082069688984,
    0.5684352689748512932705226972873692126743, 0.05825871557215827200814768021863420902155,
    0.1364317403482215641609022744494239843327, 0.03057013983082797397721005067920369646664, 0.0,
};
/* the 8th-order weights (b plus the published low - high differences, summed to 40 digits) */
static const double vern98_d[VERN98_S] = {
    0.01996996514886773085518508418098868756464,
    0, 0, 0,
    0, 0, 0,
    2.191499304949330054530747099310837524864, 0.0885707184820843803083372203178635886295, 0.1140560234865965622484956605091432032674, 0.2533163805345107065564577734569651977347, -2.056564386240941011158999594595981300493, 0.3408096799013119935160094894224543812830,
    0, 0, 0.04834231373823958314376726739772871714902,
};
static const struct cl_tableau vern98 = {VERN98_S, 9, 8, vern98_c, vern98_A, vern98_b, vern98_d};

/* ERKStep: fixed or (with an embedding) adaptive steps, crossings by its root finder, and the
 * Hermite interpolant of degree q - 1 at outputs, which ERKStep caps at 5 (at least 1). */
#define ERK_CAPS(p)                                                                                \
    (CL_CAP(CL_CAP_FIXED_STEP) | CL_CAP(CL_CAP_CROSSINGS) | CL_CAP(CL_CAP_ROOT_FINDING) |         \
     CL_CAP(CL_CAP_ERK_TABLE) | CL_CAP(CL_CAP_CONTROLLER) | CL_CAP(CL_CAP_STABILITY_LIMIT) |      \
     ((p) > 0 ? CL_CAP(CL_CAP_ADAPTIVE) : 0u))
#define ERK_DENSE(q) ((q) - 1 > 5 ? 5 : (q) - 1 < 1 ? 1 : (q) - 1)
#define ERK(id, al, s_, q_, p_, doc_) ERK_WAS(id, al, NULL, s_, q_, p_, doc_)
#define ERK_WAS(id, al, was, s_, q_, p_, doc_)                                                     \
    {.name = #id, .alias = al, .former = was, .engine = &cl_engine_arkode_erk, .variant = id,       \
     .q = q_, .p = p_, .stages = s_, .dense_degree = ERK_DENSE(q_), .caps = ERK_CAPS(p_), .doc = doc_}
#define TABLE(nm, tab_, q_, p_, s_, doc_)                                                          \
    {.name = nm, .engine = &cl_engine_arkode_erk, .variant = -1, .tab = &tab_, .q = q_, .p = p_,    \
     .stages = s_, .dense_degree = ERK_DENSE(q_), .caps = ERK_CAPS(p_), .doc = doc_}
/* CVODE: adaptive only, variable order up to q, interpolant of the current order, root finder. */
#define CVODE_CAPS                                                                                 \
    (CL_CAP(CL_CAP_ADAPTIVE) | CL_CAP(CL_CAP_CROSSINGS) | CL_CAP(CL_CAP_ROOT_FINDING) |           \
     CL_CAP(CL_CAP_MULTISTEP))
#define CVODE(nm, al, lmm_, q_, caps_, doc_)                                                       \
    {.name = nm, .alias = al, .engine = &cl_engine_cvode, .variant = lmm_, .q = q_,                 \
     .dense_degree = q_, .caps = caps_, .doc = doc_}
/* GSL: no dense output, no root finder (crossings by step-end sign changes). */
#define GSL_ONESTEP_CAPS (CL_CAP(CL_CAP_ADAPTIVE) | CL_CAP(CL_CAP_FIXED_STEP) | CL_CAP(CL_CAP_CROSSINGS))
#define GSL(nm, al, v, q_, p_, s_, caps_, doc_) GSL_WAS(nm, al, NULL, v, q_, p_, s_, caps_, doc_)
#define GSL_WAS(nm, al, was, v, q_, p_, s_, caps_, doc_)                                           \
    {.name = nm, .alias = al, .former = was, .engine = &cl_engine_gsl, .variant = v, .q = q_,       \
     .p = p_, .stages = s_, .caps = caps_, .doc = doc_}

/* SPRKStep: symplectic partitioned Runge-Kutta tables by their SUNDIALS names, fixed steps only
 * (no error estimate), for separable systems (struct cl_system.separable); crossings by its root
 * finder, Lagrange interpolation of degree min(q - 1, 5) (at least 1) between step ends. */
#define SPRK_CAPS                                                                                  \
    (CL_CAP(CL_CAP_FIXED_STEP) | CL_CAP(CL_CAP_CROSSINGS) | CL_CAP(CL_CAP_ROOT_FINDING) |         \
     CL_CAP(CL_CAP_SYMPLECTIC))
#define SPRK(id, al, s_, q_, doc_)                                                                 \
    {.name = #id, .alias = al, .engine = &cl_engine_arkode_sprk, .variant = id, .q = q_,            \
     .stages = s_, .dense_degree = ERK_DENSE(q_), .caps = SPRK_CAPS, .doc = doc_}

const struct cl_method cl_methods[] = {
    TABLE("euler", euler, 1, 0, 1, "forward Euler (fixed step)"),
    TABLE("heun", heun, 2, 0, 2, "Heun's method, the thesis's RK2 (fixed step)"),
    TABLE("rk4", rk4, 4, 0, 4, "classical Runge-Kutta (fixed step)"),
    /* not scipy's DOP853: ARKODE controls the 5th-order embedding's error alone, scipy Hairer's 5th/3rd
     * combination (Hairer-Norsett-Wanner I, sec. II.10, eq. (10.17)); the factor measured by
     * bench/dop853_tolerance.py into bench/dop853_tolerance.txt, checked by tests/test_dop853_tolerance.py */
    TABLE("dop853", dop853, 8, 5, 12, "Dormand-Prince 8(5), Hairer's DOP853 coefficients with ARKODE's 5th-order "
          "error estimate (not scipy's 5th/3rd): scipy DOP853's error at rtol r takes rtol 15-290 r here"),
    TABLE("pd87", pd87, 8, 7, 13, "Prince-Dormand 8(7) in ARKODE (GSL rk8pd's coefficients; 7th-order embedding)"),
    TABLE("vern98", vern98, 9, 8, 16, "Verner's most efficient 9(8) in ARKODE (16 stages; 8th-order embedding)"),
    ERK_WAS(ARKODE_HEUN_EULER_2_1_2, "arkode_heun_euler", "heun_euler", 2, 2, 1,
            "Heun-Euler 2(1): heun with an embedded Euler step, ARKODE's table"),
    ERK(ARKODE_BOGACKI_SHAMPINE_4_2_3, "bs32", 4, 3, 2, "Bogacki-Shampine 3(2), scipy's RK23"),
    ERK(ARKODE_ARK324L2SA_ERK_4_2_3, "ark324", 4, 3, 2, "Kennedy-Carpenter ARK3(2)4L[2]SA, explicit part"),
    ERK(ARKODE_ZONNEVELD_5_3_4, "zonneveld43", 5, 4, 3, "Zonneveld 4(3)"),
    ERK(ARKODE_ARK436L2SA_ERK_6_3_4, "ark436", 6, 4, 3, "Kennedy-Carpenter ARK4(3)6L[2]SA, explicit part"),
    ERK(ARKODE_SAYFY_ABURUB_6_3_4, "sayfy_aburub43", 6, 4, 3, "Sayfy-Aburub 4(3)"),
    ERK(ARKODE_CASH_KARP_6_4_5, "cash_karp54", 6, 5, 4, "Cash-Karp 5(4)"),
    ERK(ARKODE_FEHLBERG_6_4_5, "fehlberg45", 6, 5, 4, "Fehlberg 5(4)"),
    ERK(ARKODE_DORMAND_PRINCE_7_4_5, "rk45", 7, 5, 4, "Dormand-Prince 5(4), scipy's RK45"),
    ERK(ARKODE_ARK548L2SA_ERK_8_4_5, "ark548", 8, 5, 4, "Kennedy-Carpenter ARK5(4)8L[2]SA, explicit part"),
    ERK(ARKODE_VERNER_8_5_6, "verner65", 8, 6, 5, "Verner 6(5)"),
    ERK(ARKODE_FEHLBERG_13_7_8, "fehlberg78", 13, 8, 7, "Fehlberg 8(7)"),
    ERK(ARKODE_KNOTH_WOLKE_3_3, "knoth_wolke3", 3, 3, 0, "Knoth-Wolke 3 (fixed step)"),
    ERK(ARKODE_ARK437L2SA_ERK_7_3_4, "ark437", 7, 4, 3, "Kennedy-Carpenter ARK4(3)7L[2]SA, explicit part"),
    ERK(ARKODE_ARK548L2SAb_ERK_8_4_5, "ark548b", 8, 5, 4, "Kennedy-Carpenter ARK5(4)8L[2]SAb, explicit part"),
    /* new in SUNDIALS 6.7-7.1. Not offered: ARKODE_VERNER_9_5_6 and ARKODE_VERNER_13_7_8, whose
     * 7.1.1 coefficients satisfy their order conditions only to 2e-10 and 5e-12 (test_integrators'
     * check; observed order 2.1 instead of 6 and 7.0 instead of 8 on the Fig 2.1 problem). */
    ERK(ARKODE_ARK2_ERK_3_1_2, "ark2", 3, 2, 1, "ARK2 2(1) (Giraldo et al.), explicit part"),
    ERK(ARKODE_SOFRONIOU_SPALETTA_5_3_4, "sofroniou_spaletta43", 5, 4, 3, "Sofroniou-Spaletta 4(3)"),
    ERK(ARKODE_SHU_OSHER_3_2_3, "shu_osher32", 3, 3, 2, "Shu-Osher SSP 3(2)"),
    ERK(ARKODE_VERNER_10_6_7, "verner76", 10, 7, 6, "Verner 7(6) efficient, 10 stages"),
    ERK_WAS(ARKODE_VERNER_16_8_9, "arkode_verner98", "verner98", 16, 9, 8,
            "Verner 9(8) efficient, 16 stages, as ARKODE ships it (vern98: chaoslab's table)"),
    ERK_WAS(ARKODE_FORWARD_EULER_1_1, "arkode_euler", "forward_euler", 1, 1, 0,
            "forward Euler, ARKODE's table (fixed step)"),
    ERK(ARKODE_RALSTON_EULER_2_1_2, "ralston21", 2, 2, 1, "Ralston 2(1)"),
    ERK(ARKODE_EXPLICIT_MIDPOINT_EULER_2_1_2, "midpoint21", 2, 2, 1, "explicit midpoint 2(1)"),
    CVODE("cvode_adams", "adams", CV_ADAMS, 12, CVODE_CAPS,
          "CVODE Adams-Moulton, orders 1-12, fixed-point iteration (non-stiff)"),
    CVODE("cvode_bdf", "bdf", CV_BDF, 5, CVODE_CAPS | CL_CAP(CL_CAP_JACOBIAN),
          "CVODE BDF, orders 1-5, Newton with dense direct solver and analytic Jacobian (stiff)"),
    GSL_WAS("gsl_rk8pd", NULL, "rk8pd", CL_GSL_RK8PD, 8, 7, 13, GSL_ONESTEP_CAPS,
        "GSL odeiv2 Prince-Dormand 8(7) (GSL's own stepping; outputs exact, no dense output)"),
    GSL("gsl_rkck", "rkck", CL_GSL_RKCK, 5, 4, 6, GSL_ONESTEP_CAPS, "GSL odeiv2 Cash-Karp 5(4)"),
    GSL("gsl_rkf45", "rkf45", CL_GSL_RKF45, 5, 4, 6, GSL_ONESTEP_CAPS, "GSL odeiv2 Runge-Kutta-Fehlberg 4(5)"),
    GSL("gsl_rk4", NULL, CL_GSL_RK4, 4, 0, 4, GSL_ONESTEP_CAPS,
        "GSL odeiv2 classical RK4 (fixed step; adaptive via GSL's step doubling)"),
    /* through GSL's driver: adaptive only, no crossings */
    GSL("gsl_msadams", "msadams", CL_GSL_MSADAMS, 12, 0, 0, CL_CAP(CL_CAP_ADAPTIVE) | CL_CAP(CL_CAP_MULTISTEP),
        "GSL odeiv2 variable-order Adams (orders 1-12, functional iteration)"),
    SPRK(ARKODE_SPRK_EULER_1_1, NULL, 1, 1, "symplectic Euler (SPRK, fixed step)"),
    SPRK(ARKODE_SPRK_LEAPFROG_2_2, "leapfrog", 2, 2, "Stormer-Verlet leapfrog (SPRK, fixed step)"),
    SPRK(ARKODE_SPRK_PSEUDO_LEAPFROG_2_2, NULL, 2, 2, "pseudo-leapfrog, velocity first (SPRK, fixed step)"),
    SPRK(ARKODE_SPRK_MCLACHLAN_2_2, NULL, 2, 2, "McLachlan's optimal 2-stage order 2 (SPRK, fixed step)"),
    SPRK(ARKODE_SPRK_RUTH_3_3, NULL, 3, 3, "Ruth 1983, order 3 (SPRK, fixed step)"),
    SPRK(ARKODE_SPRK_MCLACHLAN_3_3, NULL, 3, 3, "McLachlan 1992, order 3 (SPRK, fixed step)"),
    SPRK(ARKODE_SPRK_CANDY_ROZMUS_4_4, NULL, 4, 4, "Candy-Rozmus 1991, order 4 (SPRK, fixed step)"),
    SPRK(ARKODE_SPRK_MCLACHLAN_4_4, "mclachlan4", 4, 4, "McLachlan 1992, order 4 (SPRK, fixed step)"),
    SPRK(ARKODE_SPRK_MCLACHLAN_5_6, NULL, 6, 5, "McLachlan 1992, order 5 (SPRK, fixed step)"),
    SPRK(ARKODE_SPRK_YOSHIDA_6_8, "yoshida6", 8, 6, "Yoshida 1990, order 6 (SPRK, fixed step)"),
    SPRK(ARKODE_SPRK_SUZUKI_UMENO_8_16, "suzuki8", 16, 8, "Suzuki-Umeno 1993, order 8 (SPRK, fixed step)"),
    SPRK(ARKODE_SPRK_SOFRONIOU_10_36, "sofroniou10", 36, 10, "Sofroniou-Spaletta 2005, order 10 (SPRK, fixed step)"),
    {.name = NULL},
};

/* Relaxation: an ERKStep table, order >= 2, no negative weight (custom tables here, ARKODE's loaded). */
static int relaxable(const struct cl_method *m)
{
    if (!(m->caps & CL_CAP(CL_CAP_ERK_TABLE)) || m->q < 2) {
        return 0;
    }
    if (m->tab) {
        for (int i = 0; i < m->tab->s; i++) {
            if (m->tab->b[i] < 0.0) {
                return 0;
            }
        }
        return 1;
    }
    ARKodeButcherTable B = ARKodeButcherTable_LoadERK((ARKODE_ERKTableID)m->variant);
    int ok = B != NULL;
    for (int i = 0; B && i < B->stages; i++) {
        ok = ok && B->b[i] >= 0.0;
    }
    ARKodeButcherTable_Free(B);
    return ok;
}

void cl_method_describe(const struct cl_method *m, struct cl_method_about *about)
{
    *about = (struct cl_method_about){.name = m->name,
                                      .alias = m->alias,
                                      .former = m->former,
                                      .q = m->q,
                                      .p = m->p,
                                      .stages = m->stages,
                                      .doc = m->doc};
}

int cl_method_can(const struct cl_method *m, enum cl_method_cap cap)
{
    switch (cap) {
    case CL_CAP_RELAXATION:
        return relaxable(m);
    case CL_CAP_EMBEDDED:
        return m->p > 0;
    case CL_CAP_DENSE_OUTPUT:
        return m->dense_degree > 0;
    default:
        return (m->caps & CL_CAP(cap)) != 0;
    }
}

int cl_method_exact_default(const struct cl_method *m, int fixed_step)
{
    return fixed_step || !cl_method_can(m, CL_CAP_DENSE_OUTPUT) || m->dense_degree < m->q - 1;
}

const char *cl_method_engine_name(const struct cl_method *m)
{
    return m->engine->name;
}

/* SUNDIALS' controllers by enum cl_controller; the constructors set their default parameters. */
const struct cl_controller_def cl_controllers[] = {
    [CL_CTRL_NONE] = {"default", NULL, 0},
    [CL_CTRL_PID] = {"pid", SUNAdaptController_PID, 0},
    [CL_CTRL_PI] = {"pi", SUNAdaptController_PI, 0},
    [CL_CTRL_I] = {"i", SUNAdaptController_I, 0},
    [CL_CTRL_EXPGUS] = {"expgus", SUNAdaptController_ExpGus, 0},
    [CL_CTRL_IMPGUS] = {"impgus", SUNAdaptController_ImpGus, 0},
    [CL_CTRL_IMEXGUS] = {"imexgus", SUNAdaptController_ImExGus, 0},
    [CL_CTRL_SODERLIND] = {"soderlind", SUNAdaptController_Soderlind, 1},
    {NULL, NULL, 0},
};

const char *cl_controller_name(int c)
{
    return c >= 0 && c <= CL_CTRL_SODERLIND ? cl_controllers[c].name : "?";
}

int cl_controller_find(const char *name)
{
    for (int i = 0; cl_controllers[i].name; i++) {
        if (strcmp(cl_controllers[i].name, name) == 0) {
            return i;
        }
    }
    return -1;
}

int cl_method_stability_auto(const struct cl_method *m, int fixed_step, int has_jac)
{
    return cl_method_can(m, CL_CAP_STABILITY_LIMIT) && !fixed_step && has_jac;
}
