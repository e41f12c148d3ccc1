"""The three public obstacle-crossing datasets: where they come from, which files, and how to get them.

Each :class:`DatasetSpec` pins an upstream git repository at one commit and lists the files used, with the
sha256 of each (computed from the byte-for-byte mirror in ../shared/datasets). A dataset lives in
``data/external/<name>/`` (:func:`dataset_root`; gitignored) with the upstream layout below that root, so a
loader reads a fetched copy and a fresh clone of the upstream repository alike.

- ``obstacle-phase datasets list``: which datasets are present and whether every file matches its sha256;
- ``obstacle-phase datasets fetch NAME``: clone the pinned commit of the upstream repository (``git``; needs
  network access) and copy the listed files in;
- ``obstacle-phase datasets fetch NAME --from DIR``: copy them from a local mirror (e.g.
  ``../shared/datasets/<name>``).

Every fetch writes into ``data/external/.<name>.partial`` and renames it into place only once all files are
there and verified: a failed fetch leaves nothing half written.

What reads a dataset reads only what the registry pins (:func:`check_external`, :func:`keep_verified`, run by
the workflow when it is parsed): a dataset folder whose pinned files do not all match their sha256 is refused
(one line naming the first file); a file below a dataset folder that the registry does not pin (an extra
subject folder, a stray export) is listed in one warning line and left out; a folder in ``data/external`` that
is no registered dataset likewise. :func:`is_pinned` says whether a file or folder is one the registry pins,
for a reader that uses an unpinned folder only because the config names it (with its own "unverified"
warning). Setting the environment variable ``OBSTACLE_PHASE_EXTERNAL=unverified`` uses datasets that do not
verify, with one warning line each (test fixtures laid out like the real datasets). None of the upstream repositories states a
licence: the files are used for validation only, cited, and never committed.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

from obstacle_phase.errors import DataError

#: the environment variable that sets how external datasets are used: ``off`` plans the workflow as on a fresh
#: clone, whatever data/external/ holds (the README's rule graph); ``unverified``: see above
EXTERNAL_ENV = "OBSTACLE_PHASE_EXTERNAL"

NO_LICENCE = "no licence stated"


@dataclass(frozen=True)
class DatasetFile:
    """One file: its path below the dataset root, its sha256, size in bytes, and its path upstream (the same
    unless the mirror renamed it)."""

    path: str
    sha256: str
    size_bytes: int
    upstream_path: str | None = None

    @property
    def source_path(self) -> str:
        return self.upstream_path or self.path


@dataclass(frozen=True)
class DatasetSpec:
    name: str
    title: str
    #: git URL of the upstream repository
    upstream_url: str
    #: the pinned commit (40 hex digits)
    commit: str
    citation: str
    description: str
    files: tuple[DatasetFile, ...] = field(default_factory=tuple)
    licence: str = NO_LICENCE

    @property
    def size_bytes(self) -> int:
        return sum(f.size_bytes for f in self.files)


_AW = "Data/Awinda IMUs/Test 4/MT_2026-06-18_12h51_01210270-000-000_"
_KIEL = "motion_systemvalidation/sub-pp003/motion/sub-pp003_task-obstacleHigh_tracksys-"

DATASETS: dict[str, DatasetSpec] = {
    spec.name: spec
    for spec in (
        DatasetSpec(
            name="xu2025-cross-obstacle",
            title="CROSS_OBSTACLE_DATASET (Xu et al.): hip/knee/ankle angles over obstacles of 0-300 mm",
            upstream_url="https://github.com/Hanyang-Xu/CROSS_OBSTACLE_DATASET.git",
            commit="81849cf5933952953544c9ea48591ac191d81bc2",
            citation=("Huang et al. 2025, obstacle crossing of able-bodied adults at five heights, arXiv "
                      "2504.19149; data: github.com/Hanyang-Xu/CROSS_OBSTACLE_DATASET"),
            description=("subjects AB01-AB08 of 10, one workbook per subject and limb (Datasets/ABxx/{Left,Right}"
                         ".xlsx), 101-point gait cycles per trial, obstacle heights 0/75/150/225/300 mm"),
            files=(
                DatasetFile("Datasets/AB01/Left.xlsx", "5131cdfc42638a0a331f64825eaceadc257ded1fbcf1a2554f5473f6fc387e70", 363247),
                DatasetFile("Datasets/AB01/Right.xlsx", "cbc0c0cd88bc1febeee8c999955e6f18b7778c9205bc78c665d4c9d866222f14", 324111),
                DatasetFile("Datasets/AB02/Left.xlsx", "fd8655d32f2bd4dcd26e5226bcd8a8d9ba80b3ad1b2179da0f610cb560a0f0c6", 403461),
                DatasetFile("Datasets/AB02/Right.xlsx", "94546486e05bea370efc9cbca836b4539bde2f116f38bfd5fcd9a32ba0563957", 391604),
                DatasetFile("Datasets/AB03/Left.xlsx", "4b5362a7425a8767b1f9d48acdad8b65b7c022f520e967ea424a5a47acb4678f", 417546),
                DatasetFile("Datasets/AB03/Right.xlsx", "6251d306740ab352d055ec798387c2594319bb0905822ebaa771bef94f54040f", 374165),
                DatasetFile("Datasets/AB04/Left.xlsx", "a2d8a248ad25a19b80a596e9935a402c951c41222294eb48f3965771fa86d364", 353180),
                DatasetFile("Datasets/AB04/Right.xlsx", "033d9e96b66c839b48ecfaca537daef0f5bf5840d8bed81f2ebcfa99c91c1831", 366454),
                DatasetFile("Datasets/AB05/Left.xlsx", "06b910dd933df8bd6ef0c33ed9e56866925ee71d911146d12b5396fdcedac7a3", 382891),
                DatasetFile("Datasets/AB05/Right.xlsx", "a5baab4777309cc485c92e012c1fe06311d3d4890d49cb3b5bda24bfd577f301", 383759),
                DatasetFile("Datasets/AB06/Left.xlsx", "511d6c7e3fcafe9d5d78ebb244d3652e4b324f953cb08e6b10497f468c80cd53", 399791),
                DatasetFile("Datasets/AB06/Right.xlsx", "a29f4e35aabe244b399576cc34049e76c080ea6e47ca14d9a18281f8a4c33eac", 394182),
                DatasetFile("Datasets/AB07/Left.xlsx", "fdbeccb4851d7eea5e6a491018f165db39886070fc5c53382b6a0c4063c8218c", 375699),
                DatasetFile("Datasets/AB07/Right.xlsx", "b2e942f43243de43d4d957cbe22e7750c2061592b81b2a1c222a59c187f65d6f", 407118),
                DatasetFile("Datasets/AB08/Left.xlsx", "97017f7497f685724607616a74b1a95b98c60c35631bf18ef87284c09e476e73", 421487),
                DatasetFile("Datasets/AB08/Right.xlsx", "568d093cffa2e883a668360f3743a40677b1cee67290aa17a2e7239b5d9a87b8", 423356),
                DatasetFile("UPSTREAM_README.md", "c9333593d5a607befe3cd7da61d9f910f175150efdcc2dfd63156fc02c360672", 2541,
                            upstream_path="README.md"),
            ),
        ),
        DatasetSpec(
            name="kiel2021-obstacle-bids",
            title="Mobilise-D / Kiel system validation, BIDS-motion: sub-pp003 walking over a high obstacle",
            upstream_url="https://github.com/bids-standard/bids-examples.git",
            commit="7fa33db1d2376630bae670687effd733f8ec1e9d",
            citation=("Warmerdam E, Romijnders R, Geritz J, et al. Proposed mobility assessments with "
                      "simultaneous full-body inertial measurement units and optical motion capture in healthy "
                      "adults and neurological patients for future validation studies: study protocol. Sensors "
                      "2021, 21(17):5833, doi 10.3390/s21175833; BIDS example motion_systemvalidation"),
            description=("Qualisys optical motion capture (53 markers, 199.86 Hz) and 16 Noraxon IMUs (200 Hz), "
                         "task obstacleHigh (obstacle about 205 mm), about 7 s"),
            files=(
                DatasetFile("motion_systemvalidation/dataset_description.json", "7d97f0dec994d89ee939805f1b93555c76a49eb4bb7a466bcf1fcfb4d52fd416", 768),
                DatasetFile("motion_systemvalidation/participants.tsv", "2d33c9bce01131de90f6ae025748c481018a4c1199a962652b75c5ac9662dfae", 45),
                DatasetFile(_KIEL + "imu_channels.tsv", "ab4a320fdcb1b442751d39a56380dbe71567f4c4a28d658941f69584b585da9a", 8045),
                DatasetFile(_KIEL + "imu_motion.json", "921023d7d38dd6af80580a181319ba10930d889e64dadf7e7da7e6f5410588ef", 640),
                DatasetFile(_KIEL + "imu_motion.tsv", "adf3d9123f60c0dd5ac9f9fc753731c6227455224f7f25a93d13af6fec4398b6", 4173939),
                DatasetFile(_KIEL + "omc_channels.tsv", "01af4762c5caecdde0408a390da323f317875a160c48d09b050d4abf2333c478", 6698),
                DatasetFile(_KIEL + "omc_motion.json", "d5a5298febd8bc1b8d54af0faf88c0a3b9f05de10f1399242bc472ffa4809bc7", 657),
                DatasetFile(_KIEL + "omc_motion.tsv", "8743223932b97818a90795167c248c9e204601fce6a1a9c204917af62a361038", 3825917),
                DatasetFile("motion_systemvalidation/sub-pp003/sub-pp003_scans.tsv", "37e26094cd8457a0f080f304c8272925fc14ccdfa4b065582ba7a83c7d8b2450", 514),
            ),
        ),
        DatasetSpec(
            name="awinda-obstacle-laps",
            title="IMU obstacle-crossing analysis (Sharafian): Xsens Awinda laps with obstacle crossings",
            upstream_url="https://github.com/ehsansharafianm/imu-obstacle-crossing-analysis.git",
            commit="8c106b3c7376229fadbdcc71679ba1f4aa62cba0",
            citation=("E. Sharafian M., imu-obstacle-crossing-analysis (Awinda / Dot IMU analysis pipeline), "
                      "github.com/ehsansharafianm/imu-obstacle-crossing-analysis, Tests 4 and 6-10"),
            description=("8 Xsens MTw2 (Awinda) IMUs at 40 Hz, MT Manager 2022 text exports of Tests 4 and 6-10 "
                         "(one subject each; the .mtb left out), the Dot logger crossing labels, the OpenSim IMU "
                         "mapping"),
            files=(
                DatasetFile("Analysis/Setup/myIMUMappings.xml", "d903cd7d65ca286064135d99fcd47e93745c316a56b888913d79991ef6170242", 3389),
                DatasetFile(_AW + "00B4AB22.txt", "419e662b993563c54ef5f39c94151eb88475ab4e7089ccda4c6958788d6397e1", 251822),
                DatasetFile(_AW + "00B4AB23.txt", "eca7a686cef6bc4ede258ec1d02772b0a72d5219a1fde0b92426df6108f7b4eb", 249801),
                DatasetFile(_AW + "00B4AB25.txt", "d027fa09c52e1f5446e767e40d9bcf7dcd97e6ce95b3c686bab8a1a8e97fc3c2", 251813),
                DatasetFile(_AW + "00B4AB26.txt", "5c3020095c80ddad188b6b39fe1369c23d9dff812e4caf9dbafb98fee3168bbb", 246100),
                DatasetFile(_AW + "00B4AB27.txt", "6ac4de4ceffebd76b73d2a70775dc1b024674269bfcafc171a033eb8472faf7c", 250584),
                DatasetFile(_AW + "00B4AB29.txt", "f8e389b77e83f8ad59004e64c46da4bd3baa9b4ceea40d5345faa590417525e0", 251754),
                DatasetFile(_AW + "00B4AB2B.txt", "2a43abb57787df15ce367459bc503e25796ab56c978e2145ce65f4c0ce83fcba", 250138),
                DatasetFile(_AW + "00B4AB2D.txt", "d35f1cf889f5737eedcd8e838dd806bf01c7801937f6a8814ee3b82826551048", 251412),
                DatasetFile("Data/Dot IMUs/Test 4/FeatureLog_IMU1_Subject4_Jun 18, 2026 12_50_38 PM.csv", "0be5a3b69defb593c0a18d5204ee2fa11ed76d7ccc2cf8c44d465a43f17a5352", 1989),
                DatasetFile("Data/Dot IMUs/Test 4/FeatureLog_IMU2_Subject4_Jun 18, 2026 12_50_38 PM.csv", "e5ecf122a0c9bba676127c874b708094e3c3d19332d7b55a9eb45856d6940de9", 1759),
                DatasetFile("Data/Dot IMUs/Test 4/Logger Subject 4 Jun 18, 2026 12_47_23 PM.txt", "e8a0af5f5cf726b56ecaf344356e03f5b0a3b3a83c6c0538566eaae49ed224f7", 40867),
                DatasetFile("Data/Awinda IMUs/Test 6/MT_2026-06-22_12h38_01210270-000-000_00B4AB22.txt", "ed45e23d9adeebb3d93c1f428c3bb6f89cd4d2d7df3ec3faf8016d717b0bbe0a", 822433),
                DatasetFile("Data/Awinda IMUs/Test 6/MT_2026-06-22_12h38_01210270-000-000_00B4AB23.txt", "f042c1d514485330c6303a541b5833d512a223528cac3a478ba36c2ed77cfc4a", 829348),
                DatasetFile("Data/Awinda IMUs/Test 6/MT_2026-06-22_12h38_01210270-000-000_00B4AB25.txt", "8f5e41d573a137c67dc43e57cd4366a981b1812fe7a0ef8a81c74a8c76b4089b", 825574),
                DatasetFile("Data/Awinda IMUs/Test 6/MT_2026-06-22_12h38_01210270-000-000_00B4AB26.txt", "4a6861630dd78c41b13ed635050ac069c7cbf3cd3ad553648599a9bef8713be8", 820393),
                DatasetFile("Data/Awinda IMUs/Test 6/MT_2026-06-22_12h38_01210270-000-000_00B4AB27.txt", "47eea16064ca2e04decb5443cbe6c97aaa09eaa0f4d07d738fe12557bb295005", 821543),
                DatasetFile("Data/Awinda IMUs/Test 6/MT_2026-06-22_12h38_01210270-000-000_00B4AB29.txt", "14649a67a3e2fea713c76f8a6575e4f8ca1c0982e8d869eacaf903fa4c392333", 827701),
                DatasetFile("Data/Awinda IMUs/Test 6/MT_2026-06-22_12h38_01210270-000-000_00B4AB2B.txt", "ef8edbd03ea6622d7d2829a75e1c1ddcb96ee764c318a529141871b1b5e47930", 821683),
                DatasetFile("Data/Awinda IMUs/Test 6/MT_2026-06-22_12h38_01210270-000-000_00B4AB2D.txt", "5845b497e4b80c25fe3507436514b2adfd683732d6ffb0e1651b19e7a1f66180", 821549),
                DatasetFile("Data/Dot IMUs/Test 6/FeatureLog_IMU1_Subject6_Jun 22, 2026 12_38_00 PM.csv", "708a6cbc17d75af33224cbaf1c829a8a1d7bd88c47de147a779763df0ace80f6", 10865),
                DatasetFile("Data/Dot IMUs/Test 6/FeatureLog_IMU2_Subject6_Jun 22, 2026 12_38_00 PM.csv", "ffd61b0fa1ee1d50cc22b7861b62b397bf4d8f732cfca134dc474db7695bfa03", 10701),
                DatasetFile("Data/Dot IMUs/Test 6/Logger Subject 6 Jun 22, 2026 12_29_13 PM.txt", "ae6f8c81f0bae7422808c72a9b8958d19d13beb7c43f575aca9d4ef0d95843de", 140533),
                DatasetFile("Data/Awinda IMUs/Test 7/MT_2026-06-23_11h23_01210270-000-000_00B4AB22.txt", "c0592bc58baeafd32d5a4489dcf07895fbcb0b42384a8e3a6cca2c111661f77f", 932485),
                DatasetFile("Data/Awinda IMUs/Test 7/MT_2026-06-23_11h23_01210270-000-000_00B4AB23.txt", "d340f86d1b21e4be8b08011d6285fcd09e01a5ca5e601dedfc99391547350f3e", 933338),
                DatasetFile("Data/Awinda IMUs/Test 7/MT_2026-06-23_11h23_01210270-000-000_00B4AB25.txt", "55b0d712b0b00325e5b88224ee165183a60470c79644a4cc429dc7aafcd0107e", 938919),
                DatasetFile("Data/Awinda IMUs/Test 7/MT_2026-06-23_11h23_01210270-000-000_00B4AB26.txt", "69783e7f3353ffe182ce72284ab981d9b4e2522e8db3d8d7eaec90723e8c2018", 921001),
                DatasetFile("Data/Awinda IMUs/Test 7/MT_2026-06-23_11h23_01210270-000-000_00B4AB27.txt", "a1fdfc8064ec425881dbf4ce78f3f9c48a0cf811cda3d259c02dc8f6a48f4b19", 931468),
                DatasetFile("Data/Awinda IMUs/Test 7/MT_2026-06-23_11h23_01210270-000-000_00B4AB29.txt", "da917f0496a665de15b56c1316ee46b53a9b77bcd8f57b3a36b237f006718c94", 939853),
                DatasetFile("Data/Awinda IMUs/Test 7/MT_2026-06-23_11h23_01210270-000-000_00B4AB2B.txt", "9a7ccdccb618497ebc1dea1a6220bc24d355e0f7940e32b39cb7ebbfeace5dcf", 932976),
                DatasetFile("Data/Awinda IMUs/Test 7/MT_2026-06-23_11h23_01210270-000-000_00B4AB2D.txt", "e6c475e191af5a594e887a94b8a9ed5bd4fcf6e643a49e4804bba8cf8ec8b1ad", 929557),
                DatasetFile("Data/Dot IMUs/Test 7/FeatureLog_IMU1_Subject7_Jun 23, 2026 11_23_24 AM.csv", "a99e47dd9ae62c1221399d607dfdfb7d1ef41ff76b5654fde4ad28eb203512bb", 12570),
                DatasetFile("Data/Dot IMUs/Test 7/FeatureLog_IMU2_Subject7_Jun 23, 2026 11_23_24 AM.csv", "5699695ff8172e4664bf0cd81df7cbb54d7138c690e488014f36e8ac9253b2db", 12607),
                DatasetFile("Data/Dot IMUs/Test 7/Logger Subject 7 Jun 23, 2026 11_19_37 AM.txt", "d6b2fd5098d94da49c07dafd3b4d052cbb6a9e09c8686824ceb8ef57f4df8483", 158904),
                DatasetFile("Data/Awinda IMUs/Test 8/MT_2026-06-24_10h47_01210270-000-000_00B4AB22.txt", "d75b74b89dbd237472a36760596aaf6b78b7d10d4c58b05088b3b417907f1ab2", 832099),
                DatasetFile("Data/Awinda IMUs/Test 8/MT_2026-06-24_10h47_01210270-000-000_00B4AB23.txt", "156ede1196bdb4b71273265484369df34d3915fe96655d5c5dad28831766f5a4", 844869),
                DatasetFile("Data/Awinda IMUs/Test 8/MT_2026-06-24_10h47_01210270-000-000_00B4AB25.txt", "3d416b9ba94bbab56a6411c570981c1af27b5dff6a9d26d9e27514b8fc29af61", 842426),
                DatasetFile("Data/Awinda IMUs/Test 8/MT_2026-06-24_10h47_01210270-000-000_00B4AB26.txt", "5f154400782b4658ad98f53934afc8a4a44ab4b8006fa5603596c5e1b79770cc", 840604),
                DatasetFile("Data/Awinda IMUs/Test 8/MT_2026-06-24_10h47_01210270-000-000_00B4AB27.txt", "645cd802ca4b05f50f84eaec1ac22d46ca281b01d306e9884a15ac9256db2a4a", 837431),
                DatasetFile("Data/Awinda IMUs/Test 8/MT_2026-06-24_10h47_01210270-000-000_00B4AB29.txt", "1fefa8b12486902707c99b928f03e8a12b30d974b92e2156771e95d6c271866d", 843550),
                DatasetFile("Data/Awinda IMUs/Test 8/MT_2026-06-24_10h47_01210270-000-000_00B4AB2B.txt", "c4265218cead8905224b768f60a749f5c70c22874e948838021e658177c72b06", 837883),
                DatasetFile("Data/Awinda IMUs/Test 8/MT_2026-06-24_10h47_01210270-000-000_00B4AB2D.txt", "f8fe0df778d2b53607ed34a3db13a632d114d06c0a699038bb35cf24345338ed", 837094),
                DatasetFile("Data/Dot IMUs/Test 8/FeatureLog_IMU1_Subject8_Jun 24, 2026 10_47_08 AM.csv", "95cbe5b2ea45db40d051dba8074fecdc7444d710017609143504281bf67cac6f", 11026),
                DatasetFile("Data/Dot IMUs/Test 8/FeatureLog_IMU2_Subject8_Jun 24, 2026 10_47_08 AM.csv", "01319fc6e39135449f3fa14b3bafcfe03d361ad608fdc353a8e43e470e24295e", 10610),
                DatasetFile("Data/Dot IMUs/Test 8/Logger Subject 8 Jun 24, 2026 10_09_41 AM.txt", "de112de7fcd9f37111ae2f773c58b572f243f575830c9d8f7504c85a6632b1c0", 139271),
                DatasetFile("Data/Awinda IMUs/Test 9/MT_2026-06-24_11h03_01210270-000-000_00B4AB22.txt", "7df622b04802d0c52fbf906a8f93f0924434a648464b0c28a222b9169c66e543", 1112910),
                DatasetFile("Data/Awinda IMUs/Test 9/MT_2026-06-24_11h03_01210270-000-000_00B4AB23.txt", "3ab2ae5b1f50629101d6ae05947750e866a3315079e7ad2ce9b3e599a4ff1d59", 1135034),
                DatasetFile("Data/Awinda IMUs/Test 9/MT_2026-06-24_11h03_01210270-000-000_00B4AB25.txt", "abcf65df5da0f102c14dada412550efffaa0c001fc3389e8cc3ced4baac389a0", 1129482),
                DatasetFile("Data/Awinda IMUs/Test 9/MT_2026-06-24_11h03_01210270-000-000_00B4AB26.txt", "5dcd7f529944d0a861fbec49da298b25b030c4f098bfbc5e1e79fcf5ee140b3d", 1120689),
                DatasetFile("Data/Awinda IMUs/Test 9/MT_2026-06-24_11h03_01210270-000-000_00B4AB27.txt", "bd37f4835b01d38f56790e31fc683cb30d7b60f470c2da1e66193464a60e9df1", 1118984),
                DatasetFile("Data/Awinda IMUs/Test 9/MT_2026-06-24_11h03_01210270-000-000_00B4AB29.txt", "840c1bc682f9d1f2d973d603a5928d6cce24ee079e5572216e67d95bc890cb51", 1132711),
                DatasetFile("Data/Awinda IMUs/Test 9/MT_2026-06-24_11h03_01210270-000-000_00B4AB2B.txt", "d92522a8a896f0a1453e00073131289ac77e1163579765ba51e6aa75c1b74475", 1119582),
                DatasetFile("Data/Awinda IMUs/Test 9/MT_2026-06-24_11h03_01210270-000-000_00B4AB2D.txt", "e63c53b632f60b7e323662fb2cc390fc49666e310a70c0110e986e4ee5760485", 1122504),
                DatasetFile("Data/Dot IMUs/Test 9/FeatureLog_IMU1_Subject9_Jun 24, 2026 11_03_44 AM.csv", "0adc206f2292bb4cff1b25ea6a24b0778342b47bf64928a42170a200bb934ed2", 16264),
                DatasetFile("Data/Dot IMUs/Test 9/FeatureLog_IMU2_Subject9_Jun 24, 2026 11_03_44 AM.csv", "d126df40784b0af3f0b5a88d240559caef5a9f9e758acf816a4af63589572538", 16014),
                DatasetFile("Data/Dot IMUs/Test 9/Logger Subject 9 Jun 24, 2026 11_01_04 AM.txt", "97ee76779f873bd7f168a501e62f25aaa374398fd5d1df45ec84eb0b58aac1be", 195002),
                DatasetFile("Data/Awinda IMUs/Test 10/MT_2026-06-24_15h22_01210270-000-000_00B4AB22.txt", "e700adf85fa3c818b1185c8c44eac91ee31c27f60b57a57d40e580d7765095b2", 1258025),
                DatasetFile("Data/Awinda IMUs/Test 10/MT_2026-06-24_15h22_01210270-000-000_00B4AB23.txt", "924edb3d6af52622c527171b2a87843c6b8df624ff2039e55ad76f16e4463b5a", 1281129),
                DatasetFile("Data/Awinda IMUs/Test 10/MT_2026-06-24_15h22_01210270-000-000_00B4AB25.txt", "6f2d972328943e7ee19a5e878a6478e272719511b4feb2cc106999611d7d2431", 1275202),
                DatasetFile("Data/Awinda IMUs/Test 10/MT_2026-06-24_15h22_01210270-000-000_00B4AB26.txt", "2715fcb5c1418f4d15cf4c3d60d6954b506f83f1b841bbb1a61d6d3ad1387435", 1261378),
                DatasetFile("Data/Awinda IMUs/Test 10/MT_2026-06-24_15h22_01210270-000-000_00B4AB27.txt", "1eb2a7c09aa0e8d25970bd3884a0682b0a3fdcca037f5aa87863466c8986eb4f", 1268005),
                DatasetFile("Data/Awinda IMUs/Test 10/MT_2026-06-24_15h22_01210270-000-000_00B4AB29.txt", "1d2e1b5c77eb7de3e7010c65e83c2b90382defe6572e2f324d0f1a24fe2d5d55", 1274980),
                DatasetFile("Data/Awinda IMUs/Test 10/MT_2026-06-24_15h22_01210270-000-000_00B4AB2B.txt", "f67b8902f46f88996c9c8384c693c911ef21560da17e2b355cff50a602248783", 1268880),
                DatasetFile("Data/Awinda IMUs/Test 10/MT_2026-06-24_15h22_01210270-000-000_00B4AB2D.txt", "399554029d4f7881850485f5f2dbfec542efd6a4f5851d3e0a4c0fa43cc281c3", 1268298),
                DatasetFile("Data/Dot IMUs/Test 10/FeatureLog_IMU1_Subject10_Jun 24, 2026 3_22_13 PM.csv", "f7dcd4f29add8c943996de690a6e433534a730ea7b61fde5b70e9a9a034553b2", 18027),
                DatasetFile("Data/Dot IMUs/Test 10/FeatureLog_IMU2_Subject10_Jun 24, 2026 3_22_13 PM.csv", "fe30646d7e781016247ffa2b7fdaf1dc8583c9a92616649b002a15db393729cf", 17827),
                DatasetFile("Data/Dot IMUs/Test 10/Logger Subject 10 Jun 24, 2026 3_19_20 PM.txt", "504c8ca3eb607b6c1898092d5459df2bf1189d9977180af33fc302b4ae516498", 203326),
                DatasetFile("UPSTREAM_Analysis_README.md", "62bbf4c5afaf51109d091a73dd8859f67095e89f2e7639a1274ee3507f8cc733", 24116,
                            upstream_path="Analysis/README.md"),
            ),
        ),
    )
}

#: where datasets live, relative to the workflow folder (gitignored)
EXTERNAL_DIR = "data/external"


def _spec(name: str) -> DatasetSpec:
    if name not in DATASETS:
        raise DataError(f"dataset {name!r}: unknown (expected one of {', '.join(DATASETS)})")
    return DATASETS[name]


def external_dir(base: str | os.PathLike | None = None) -> Path:
    """``base`` if given, else ``data/external`` below the working directory (the workflow folder the command
    runs in; never the installed package's folder, which a copy of the workflow or a non-editable install
    does not read)."""
    if base is not None:
        return Path(base)
    return Path.cwd() / EXTERNAL_DIR


def dataset_root(name: str, base: str | os.PathLike | None = None) -> Path:
    """``data/external/<name>`` (below ``base`` instead of ``data/external`` if given); the folder need not
    exist."""
    return external_dir(base) / _spec(name).name


def sha256_file(path: str | os.PathLike) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


#: sha256 of files already hashed in this process, keyed by (absolute path, device, inode, size, mtime_ns): a
#: file changed since is hashed again (the workflow verifies every dataset each time it is parsed)
_SHA_CACHE: dict[tuple, str] = {}


def _sha256_cached(path: Path) -> str:
    st = path.stat()
    key = (str(path.resolve()), st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns)
    if key not in _SHA_CACHE:
        _SHA_CACHE[key] = sha256_file(path)
    return _SHA_CACHE[key]


@dataclass
class Verification:
    name: str
    root: Path
    #: files whose sha256 matches
    ok: list[str]
    #: files absent
    missing: list[str]
    #: files present with another sha256
    mismatched: list[str]
    #: files below the root that the registry does not pin (never read by the workflow), sorted
    unexpected: list[str] = field(default_factory=list)

    @property
    def present(self) -> bool:
        return self.root.is_dir() and bool(self.ok or self.mismatched or self.unexpected)

    @property
    def verified(self) -> bool:
        """Every pinned file present with its sha256 (files the registry does not pin are left out, listed in
        :attr:`unexpected`)."""
        return not self.missing and not self.mismatched

    @property
    def status(self) -> str:
        n = len(self.ok) + len(self.missing) + len(self.mismatched)
        if not self.present:
            return "absent"
        extra = ""
        if self.unexpected:
            extra = (f"; {len(self.unexpected)} file(s) the registry does not pin, left out: "
                     f"{_shortlist(self.unexpected)}")
        if self.verified:
            return f"present, verified ({n} files){extra}"
        parts = []
        if self.missing:
            parts.append(f"{len(self.missing)} missing")
        if self.mismatched:
            parts.append(f"{len(self.mismatched)} with another sha256")
        return f"present, NOT verified ({', '.join(parts)} of {n} files){extra}"

    def first_problem(self) -> str:
        """One line naming the first file that keeps the dataset from verifying ("" when it verifies)."""
        if self.mismatched:
            f = self.mismatched[0]
            want = next(x for x in _spec(self.name).files if x.path == f)
            return (f"{self.root / f}: sha256 differs from the registry's pin ({want.sha256[:16]}..., "
                    f"{want.size_bytes} bytes)")
        if self.missing:
            return f"{self.root / self.missing[0]}: missing (a file the registry pins)"
        return ""


#: at most this many paths are named in one line; the rest are counted
SHORTLIST_PATHS = 3


def _shortlist(paths: list[str]) -> str:
    more = len(paths) - SHORTLIST_PATHS
    return ", ".join(paths[:SHORTLIST_PATHS]) + (f" and {more} more" if more > 0 else "")


def _unexpected(spec: DatasetSpec, root: Path) -> list[str]:
    pinned = {f.path for f in spec.files}
    if not root.is_dir():
        return []
    out = []
    for dirpath, dirnames, filenames in os.walk(root, followlinks=False):
        dirnames.sort()
        rel_dir = Path(dirpath).relative_to(root)
        for fn in sorted(filenames):
            rel = (rel_dir / fn).as_posix()
            if rel not in pinned:
                out.append(rel)
        # a symlinked folder is not walked into: it is listed as one unexpected entry unless pinned files lie
        # below it
        for d in list(dirnames):
            if os.path.islink(os.path.join(dirpath, d)):
                rel = (rel_dir / d).as_posix()
                if not any(p.startswith(rel + "/") for p in pinned):
                    out.append(rel + "/")
    return sorted(out)


def verify(name: str, root: str | os.PathLike | None = None) -> Verification:
    """Check each listed file of dataset ``name`` below ``root`` (default :func:`dataset_root`), and list the
    files below it that the registry does not pin."""
    spec = _spec(name)
    root = Path(root) if root is not None else dataset_root(name)
    ok, missing, bad = [], [], []
    for f in spec.files:
        p = root / f.path
        if not p.is_file():
            missing.append(f.path)
        elif p.stat().st_size != f.size_bytes or _sha256_cached(p) != f.sha256:
            bad.append(f.path)
        else:
            ok.append(f.path)
    return Verification(name=name, root=root, ok=ok, missing=missing, mismatched=bad,
                        unexpected=_unexpected(spec, root))


def _unverified_allowed() -> bool:
    return os.environ.get(EXTERNAL_ENV, "").lower() == "unverified"


_WARNED: set[str] = set()


def _warn_once(line: str, warn=None) -> None:
    if line in _WARNED:
        return
    _WARNED.add(line)
    (warn or (lambda m: print(f"warning: {m}", file=sys.stderr)))(line)


def check_external(base: str | os.PathLike | None = None, warn=None) -> dict[str, Verification]:
    """Verify every dataset folder present in ``base`` (default :func:`external_dir`): ``{name: Verification}``
    of those present and verified.

    :class:`DataError` (one line naming the first file that differs or is missing, and the command that fetches
    the dataset again) for a dataset that does not verify, unless ``OBSTACLE_PHASE_EXTERNAL=unverified`` (then
    one warning line and it is returned too). One warning line (``warn``, default stderr) per dataset with
    files the registry does not pin (left out) and per folder that is no registered dataset (left out).
    Hidden entries (``.<name>.partial`` of a fetch) are skipped.
    """
    base = external_dir(base)
    out = {}
    if not base.is_dir():
        return out
    for entry in sorted(base.iterdir()):
        if entry.name.startswith("."):
            continue
        if entry.name not in DATASETS:
            _warn_once(f"{entry}: not a registered dataset (expected one of {', '.join(DATASETS)}); left out",
                       warn)
            continue
        if not entry.is_dir():
            raise DataError(f"{entry}: is a file; expected the dataset folder {entry.name}/ (remove it and "
                            f"fetch: obstacle-phase datasets fetch {entry.name} --from DIR)")
        v = verify(entry.name, entry)
        if not v.present:
            continue
        if not v.verified:
            fix = (f"fetch it again: obstacle-phase datasets fetch {entry.name} --force --from DIR, or remove "
                   f"{entry}")
            if not _unverified_allowed():
                raise DataError(f"{v.first_problem()}; dataset {entry.name} {v.status.split(';')[0]}: expected "
                                f"the pinned files ({fix})")
            _warn_once(f"{entry}: dataset NOT verified ({v.first_problem()}); used because {EXTERNAL_ENV}="
                       "unverified", warn)
        if v.unexpected:
            _warn_once(f"{entry}: {len(v.unexpected)} file(s) the registry does not pin, left out (unverified): "
                       f"{_shortlist(v.unexpected)}", warn)
        out[entry.name] = v
    return out


def _dataset_of(path: Path, base: Path) -> tuple[str, str] | None:
    """(dataset name, path relative to its root) of ``path`` below ``base``, or None."""
    try:
        rel = Path(os.path.abspath(path)).relative_to(os.path.abspath(base))
    except ValueError:
        return None
    if not rel.parts or rel.parts[0] not in DATASETS:
        return None
    return rel.parts[0], Path(*rel.parts[1:]).as_posix() if len(rel.parts) > 1 else ""


def keep_verified(paths, base: str | os.PathLike | None = None, warn=None) -> list[str]:
    """The ``paths`` (files below ``base``, default :func:`external_dir`) that the registry pins and whose
    dataset verifies (:func:`check_external`), in their order; every other path is left out (the warnings
    of :func:`check_external` name them). :class:`DataError` as :func:`check_external` for a dataset that
    does not verify."""
    base = external_dir(base)
    paths = [str(p) for p in paths]
    if not paths:
        return []
    checked = check_external(base, warn)
    out = []
    for p in paths:
        where = _dataset_of(Path(p), base)
        if where is None or where[0] not in checked:
            continue
        v = checked[where[0]]
        if where[1] in v.ok or (_unverified_allowed() and where[1] in v.mismatched):
            out.append(p)
    return out


def is_pinned(path: str | os.PathLike, base: str | os.PathLike | None = None) -> bool:
    """True when ``path`` (below ``base``, default :func:`external_dir`) is a file the registry pins, or a folder
    holding at least one file and only files the registry pins. Says nothing about the contents: whether the
    pinned files match their sha256 is :func:`check_external`'s (or :func:`verify`'s) answer."""
    base = external_dir(base)
    where = _dataset_of(Path(path), base)
    if where is None:
        return False
    name, rel = where
    pinned = {f.path for f in DATASETS[name].files}
    p = Path(path)
    if not p.is_dir():
        return rel in pinned
    root = os.path.abspath(base / name)
    files = [Path(os.path.relpath(os.path.join(d, f), root)).as_posix() for d, _, fs in os.walk(os.path.abspath(p))
             for f in fs]
    return bool(files) and all(f in pinned for f in files)


def _check_target(target: Path) -> None:
    """A fetch writes only a folder of its own: a symbolic link or a file at ``target`` is one line, even with
    --force (never deleted, nor is a link's target replaced)."""
    if target.is_symlink():
        raise DataError(f"{target}: is a symbolic link (to {os.readlink(target)}); expected a folder the fetch "
                        "owns: remove the link first (its target is never replaced)")
    if target.exists() and not target.is_dir():
        raise DataError(f"{target}: is a file; expected the dataset folder: move or remove it first")


def _install(spec: DatasetSpec, source_of, target: Path, force: bool) -> Path:
    """Copy each file from ``source_of(file) -> Path`` into a partial folder, verify, rename to ``target``."""
    _check_target(target)
    if target.exists():
        if verify(spec.name, target).verified and not force:
            return target
        if not force:
            raise DataError(f"{target}: folder: exists but does not verify against the registry "
                            f"({verify(spec.name, target).status}); pass --force to replace it")
    target.parent.mkdir(parents=True, exist_ok=True)
    partial = target.parent / f".{spec.name}.partial"
    shutil.rmtree(partial, ignore_errors=True)
    try:
        for f in spec.files:
            src = source_of(f)
            if not src.is_file():
                raise DataError(f"{src}: file: missing (expected {f.path} of dataset {spec.name})")
            dst = partial / f.path
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(src, dst)
            got = sha256_file(dst)
            if got != f.sha256:
                raise DataError(f"{src}: sha256: expected {f.sha256} ({f.path} of {spec.name} at "
                                f"{spec.commit[:12]}), got {got}")
        if target.exists():
            shutil.rmtree(target)
        partial.rename(target)
    finally:
        shutil.rmtree(partial, ignore_errors=True)
    return target


def fetch_from_mirror(name: str, mirror: str | os.PathLike, base: str | os.PathLike | None = None,
                      force: bool = False) -> Path:
    """Copy dataset ``name`` from a local mirror folder (same layout as :func:`dataset_root`), verifying each
    file's sha256; returns the dataset root. Nothing is left in place when a file is missing or differs."""
    spec = _spec(name)
    mirror = Path(mirror)
    if not mirror.is_dir():
        raise DataError(f"{mirror}: folder: missing (expected a mirror of {name} with {spec.files[0].path} ...)")
    return _install(spec, lambda f: mirror / f.path, dataset_root(name, base), force)


def _git(args: list[str], cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True, check=False)


def fetch_upstream(name: str, base: str | os.PathLike | None = None, force: bool = False,
                   url: str | None = None) -> Path:
    """Fetch the pinned commit of dataset ``name``'s upstream repository with git (``url`` overrides the
    registry's, e.g. a local mirror repository) and install the listed files, verified; returns the root.

    Only the pinned commit is fetched (shallow, blobs on demand where the server allows it); a server that
    refuses fetching by commit is cloned whole and the commit checked out.
    """
    spec = _spec(name)
    url = url or spec.upstream_url
    target = dataset_root(name, base)
    _check_target(target)
    if target.exists() and verify(name, target).verified and not force:
        return target
    if shutil.which("git") is None:
        raise DataError(f"dataset {name}: git: not found (expected git on PATH to fetch {url}; or use --from DIR)")
    with tempfile.TemporaryDirectory(prefix=f"{name}-") as tmp:
        repo = Path(tmp) / "repo"
        r = _git(["init", "-q", str(repo)])
        if r.returncode != 0:
            raise DataError(f"dataset {name}: git init: failed ({' '.join(r.stderr.split())})")
        r = _git(["-c", "protocol.version=2", "fetch", "-q", "--depth", "1", "--filter=blob:none", url,
                  spec.commit], cwd=repo)
        if r.returncode != 0:
            r = _git(["fetch", "-q", url, "+refs/heads/*:refs/remotes/origin/*"], cwd=repo)
            if r.returncode != 0:
                raise DataError(f"{url}: git fetch: failed ({' '.join(r.stderr.split())[:300]}); expected the "
                                f"repository of {name} (no network? use --from DIR with a local mirror)")
        r = _git(["-c", "advice.detachedHead=false", "checkout", "-q", spec.commit, "--",
                  *[f.source_path for f in spec.files]], cwd=repo)
        if r.returncode != 0:
            raise DataError(f"{url}: commit {spec.commit}: expected it to hold the files of {name} "
                            f"({' '.join(r.stderr.split())[:300]})")
        return _install(spec, lambda f: repo / f.source_path, target, force)
