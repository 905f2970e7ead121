"""The UE_ADL marker recordings (Vicon Nexus CSV, ``../shared/realdata/ue_adl_markers``): each subject's own
thorax frame, landmarks through every trial, measured reach geometry, and the angle files checked against them.

One concern per module, in the order the data flow through them:

| module | what |
| --- | --- |
| :mod:`.model` | the marker set: clusters, anatomical markers, which cluster carries which landmark |
| :mod:`.files` | where the recordings are (``$MOTIONSETS_UE_ADL_MARKERS_DIR``) and how their files are named |
| :mod:`.motion` | 10 Hz low-pass, speed, onset/offset at 3 % of peak speed |
| :mod:`.clusters` | Kabsch rigid fits, static calibration, landmarks through a trial, fit residuals |
| :mod:`.shoulder` | the glenohumeral centre (SCoRE; Rab et al. 2002 constant offset as fallback) |
| :mod:`.frames` | laboratory -> thorax frame from the subject's data; the reach-direction check |
| :mod:`.subject` | one subject from files to landmarks in its thorax frame |
| :mod:`.geometry` | measured reach geometry (:class:`schemas.reach_geometry.ReachGeometry`) |
| :mod:`.angles`, :mod:`.kinematics` | elbow flexion from landmarks; alignment with the angle files; forward kinematics |
| :mod:`.reference` | the geometry ``ue-adl-v2`` leaves to the subject, measured from its markers |
| :mod:`.convention_check` | ``ue-adl-v2`` against the markers, leave-subject-out |
| :mod:`.check` | the check of the angle files (``ue-adl-v1`` and ``ue-adl-v2``) as a JSON report |
| :mod:`.dataset`, :mod:`.publish` | the ``ue-adl-markers`` Real dataset: landmarks whole and aligned, measured angles |
| :mod:`.cli` | ``python -m motionsets.real.markers check|geometry|publish|reference`` |

The Nexus CSV reader itself is :mod:`motionsets.real.vicon`. Submodules are imported on use.
"""
