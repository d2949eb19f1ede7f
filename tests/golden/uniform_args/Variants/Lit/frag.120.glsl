#version 120

uniform vec4 Globals[6];
varying vec3 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = Globals[4] * (floor(pow(clamp(normalize(v_TEXCOORD0).y, 0.0, 1.0), 2.0) * 3.0) * 0.3333333432674407958984375);
}

