# trace generated using paraview version 5.11.0
#import paraview
#paraview.compatibility.major = 5
#paraview.compatibility.minor = 11

#### import the simple module from the paraview
from paraview.simple import *
#### disable automatic camera reset on 'Show'
paraview.simple._DisableFirstRenderCameraReset()

# create a new 'XML PolyData Reader'
demo01_radiusvtp = XMLPolyDataReader(registrationName='demo01_radius.vtp', FileName=['LIGAMENT_DEMO_DIR/demo01_radius.vtp'])

# create a new 'XML PolyData Reader'
demo01_ulnavtp = XMLPolyDataReader(registrationName='demo01_ulna.vtp', FileName=['LIGAMENT_DEMO_DIR/demo01_ulna.vtp'])

# create a new 'XML PolyData Reader'
demo01_landmarksvtp = XMLPolyDataReader(registrationName='demo01_landmarks.vtp', FileName=['LIGAMENT_DEMO_DIR/demo01_landmarks.vtp'])
demo01_landmarksvtp.PointArrayStatus = ['Label', 'Bone', 'PercentOfLength']

# create a new 'Ligament Sheet'
ligamentSheet1 = LigamentSheet(registrationName='LigamentSheet1', BoneA=demo01_radiusvtp,
    BoneB=demo01_ulnavtp,
    Landmarks=demo01_landmarksvtp)

# Properties modified on ligamentSheet1
ligamentSheet1.LigamentName = 'DOB'
ligamentSheet1.EndPointMode = 'Mid-point and width'
ligamentSheet1.BoneAMidLandmark = 'DOB_R'
ligamentSheet1.BoneBMidLandmark = 'DOB_U'
ligamentSheet1.BoneAWidth = 4.4
ligamentSheet1.BoneBWidth = 4.4
ligamentSheet1.InterBoneSamples = 8

# create a new 'Extrude Ligament'
extrudeLigament1 = ExtrudeLigament(registrationName='ExtrudeLigament1', Input=ligamentSheet1)

# Properties modified on extrudeLigament1
extrudeLigament1.Thickness = 1.5

# create a new 'IOM Ligaments'
iOMLigaments1 = IOMLigaments(registrationName='IOMLigaments1', Radius=demo01_radiusvtp,
    Ulna=demo01_ulnavtp,
    Landmarks=demo01_landmarksvtp,
    RadiusModel=None,
    UlnaModel=None,
    DefinitionFile='')
iOMLigaments1.Ligaments = ['CB', 'AB', 'DOAC', 'DOB', 'POC']

# Properties modified on iOMLigaments1
iOMLigaments1.Ligaments = ['CB', 'POC']

# Create a new 'Render View'
renderView1 = CreateView('RenderView')
renderView1.AxesGrid = 'GridAxes3DActor'
renderView1.StereoType = 0
renderView1.CameraFocalDisk = 1.0

# add view to a layout so it's visible in UI
AssignViewToLayout(view=renderView1, layout=None, hint=0)

# show data in view
iOMLigaments1Display = Show(iOMLigaments1, renderView1, 'UnstructuredGridRepresentation')

# trace defaults for the display properties.
iOMLigaments1Display.Representation = 'Surface'
iOMLigaments1Display.ColorArrayName = [None, '']
iOMLigaments1Display.SelectTCoordArray = 'None'
iOMLigaments1Display.SelectNormalArray = 'None'
iOMLigaments1Display.SelectTangentArray = 'None'
iOMLigaments1Display.OSPRayScaleArray = 'BoneContact'
iOMLigaments1Display.OSPRayScaleFunction = 'PiecewiseFunction'
iOMLigaments1Display.SelectOrientationVectors = 'None'
iOMLigaments1Display.ScaleFactor = 13.52646455495235
iOMLigaments1Display.SelectScaleArray = 'BoneContact'
iOMLigaments1Display.GlyphType = 'Arrow'
iOMLigaments1Display.GlyphTableIndexArray = 'BoneContact'
iOMLigaments1Display.GaussianRadius = 0.6763232277476174
iOMLigaments1Display.SetScaleArray = ['POINTS', 'BoneContact']
iOMLigaments1Display.ScaleTransferFunction = 'PiecewiseFunction'
iOMLigaments1Display.OpacityArray = ['POINTS', 'BoneContact']
iOMLigaments1Display.OpacityTransferFunction = 'PiecewiseFunction'
iOMLigaments1Display.DataAxesGrid = 'GridAxesRepresentation'
iOMLigaments1Display.PolarAxes = 'PolarAxesRepresentation'
iOMLigaments1Display.ScalarOpacityUnitDistance = 10.177187484744232
iOMLigaments1Display.OpacityArrayName = ['POINTS', 'BoneContact']
iOMLigaments1Display.SelectInputVectors = [None, '']
iOMLigaments1Display.WriteLog = ''

# init the 'PiecewiseFunction' selected for 'ScaleTransferFunction'
iOMLigaments1Display.ScaleTransferFunction.Points = [0.0, 0.0, 0.5, 0.0, 2.0, 1.0, 0.5, 0.0]

# init the 'PiecewiseFunction' selected for 'OpacityTransferFunction'
iOMLigaments1Display.OpacityTransferFunction.Points = [0.0, 0.0, 0.5, 0.0, 2.0, 1.0, 0.5, 0.0]

#================================================================
# addendum: following script captures some of the application
# state to faithfully reproduce the visualization during playback
#================================================================

# get layout
layout1 = GetLayout()

#--------------------------------
# saving layout sizes for layouts

# layout/tab size in pixels
layout1.SetSize(400, 400)

#--------------------------------------------
# uncomment the following to render all views
# RenderAllViews()
# alternatively, if you want to write images, you can use SaveScreenshot(...).